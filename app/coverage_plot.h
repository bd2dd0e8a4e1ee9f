#pragma once
// coverage.png: what a run had built against simulated time — observed volume [m³], and the
// object, room and place nodes of the DSG — one panel each.
#include <filesystem>
#include <string>
#include <vector>

#include "dsgx/builder/mapping_session.h"

namespace dsgx::app {

// Written atomically. An empty curve gives empty panels.
void writeCoveragePlot(const std::vector<builder::CoverageSample>& samples, const std::string& title,
                       const std::filesystem::path& png);

// One run's (or one planner's mean) coverage over simulated time; counts may be fractional
// (means over seeds).
struct CoverageCurve {
  std::string name;  // legend entry
  std::vector<double> t_s, objects, rooms, observed_volume_m3;
};

// `dsgx compare`'s DIR/<scene>/coverage.png: objects found, rooms found and observed volume
// [m³] against simulated time, one panel each, one coloured curve per entry with a legend;
// panels share the axes across curves. Written atomically.
void writeCoverageComparison(const std::vector<CoverageCurve>& curves, const std::string& title,
                             const std::filesystem::path& png);

}  // namespace dsgx::app
