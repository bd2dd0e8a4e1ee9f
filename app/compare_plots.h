#pragma once
// `dsgx compare`'s plots: DIR/<scene>/coverage.png with one curve per column (planners and the
// exhaustive tour), each the mean over its seeds of the runs' coverage.csv.
#include <filesystem>
#include <optional>
#include <vector>

#include "compare_table.h"
#include "coverage_plot.h"

namespace dsgx::app {

// A run's coverage.csv (t_s,observed_volume_m3,objects,rooms,places); nullopt when the file is
// missing or malformed (a failed run).
std::optional<CoverageCurve> readCoverageCsv(const std::filesystem::path& csv);

// The mean of several curves on the union of their sample times; each curve holds its last
// value after it ends (a run that stopped early keeps what it built) and its first value
// before it starts. Empty input gives an empty curve.
CoverageCurve meanCoverage(const std::vector<CoverageCurve>& curves);

// Writes DIR/<scene>/coverage.png for every scene of the table; runs without a readable
// coverage.csv are left out of their column's mean. Returns the files written.
std::vector<std::filesystem::path> writeComparisonPlots(const std::filesystem::path& dir,
                                                        const ComparisonTable& table);

}  // namespace dsgx::app
