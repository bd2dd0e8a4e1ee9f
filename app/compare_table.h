#pragma once
// The comparison table of `dsgx compare` (DIR/table.md, DIR/table.json) in the layout of the
// thesis's Table 7.1: per scene, rows are the metrics of the rooms, places and objects layers
// and the decision time; columns are the exhaustive tour (the ceiling, one deterministic run)
// then the planners; each cell is the mean ± sample standard deviation over the seeds that
// finished; the best planner of each row is in bold (higher precision, coverage, recall,
// connectivity, degree and paths found; lower errors, outside/disconnected places, clusters and
// decision time; counts and path lengths are not ranked). The exhaustive column is not ranked
// (as in the thesis: "the best among the methods compared").
//
// A run whose process failed or whose outputs are missing is collected as failed with its
// reason; a cell whose seeds all failed reads "failed (reason)".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare_manifest.h"

namespace dsgx::app {

// One run of the manifest, read back from its folder.
struct RunResult {
  CompareRun run;
  bool ok = false;
  std::string reason;                          // why it failed, empty when ok
  nlohmann::json metrics = nlohmann::json::object();  // metrics.json
  nlohmann::json summary = nlohmann::json::object();  // summary.json
};

// Reads <dir>/<run.out>/{run_status.json, metrics.json, summary.json, log.txt}. A run is
// failed when its recorded exit is not 0, when metrics.json or summary.json is missing or
// unreadable, or when it stopped on "interrupted".
RunResult readRunResult(const std::filesystem::path& dir, const CompareRun& run);

enum class Better { kHigher, kLower, kNone };

// One row: a number out of metrics.json or summary.json.
struct MetricRow {
  std::string group;     // "Rooms layer", ...
  std::string label;     // "Node precision", ...
  std::string source;    // "metrics" or "summary"
  std::string key;       // dotted path in that document, e.g. "rooms.precision"
  Better better = Better::kNone;
  enum class Format { kPercent, kCount, kDecimal, kMeters, kSeconds } format = Format::kPercent;
  std::string valid_if;  // a dotted metrics key that must be > 0 for the value to count
  bool exploration_only = false;  // not applicable to the exhaustive tour
};

// The rows of Table 7.1 (plus simulated time), in order.
const std::vector<MetricRow>& tableRows();

struct TableCell {
  std::vector<double> values;  // one per seed that finished (and whose value is valid)
  std::optional<double> mean, stddev;  // over `values`; stddev is the sample one (n - 1), 0 for n = 1
  std::vector<std::pair<std::uint64_t, std::string>> failed;  // (seed, reason)
  std::size_t runs = 0;        // seeds in the manifest
  bool not_applicable = false;
  bool best = false;
  std::string text;            // as printed (bold marks excluded)
};

struct SceneTable {
  std::string scene;
  double budget_s = 0.0;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> columns;         // exhaustive first (when planned), then planners
  std::vector<std::vector<TableCell>> cells;  // [row][column]
  std::vector<RunResult> runs;
};

struct ComparisonTable {
  std::string profile;
  std::vector<std::string> profile_overrides;
  std::vector<SceneTable> scenes;
};

// Groups results by scene (manifest order) and column (order of first appearance).
ComparisonTable buildComparisonTable(const std::vector<RunResult>& results);

std::string renderMarkdown(const ComparisonTable& table);
nlohmann::json tableToJson(const ComparisonTable& table);

// Writes DIR/table.md and DIR/table.json atomically.
void writeComparisonTable(const std::filesystem::path& dir, const ComparisonTable& table);

}  // namespace dsgx::app
