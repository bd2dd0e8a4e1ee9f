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

}  // namespace dsgx::app
