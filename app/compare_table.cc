#include "compare_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "compare_pool.h"
#include "dsgx/core/io.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

using Format = MetricRow::Format;

std::optional<double> lookup(const nlohmann::json& doc, const std::string& dotted) {
  const nlohmann::json* node = &doc;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
    const std::string part = dotted.substr(start, dot - start);
    if (!node->is_object() || !node->contains(part)) return std::nullopt;
    node = &(*node)[part];
    start = dot + 1;
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

// The last non-empty line of the run's log, shortened: usually the error it died of.
std::string lastLogLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  while (!last.empty() && (last.back() == '\r' || last.back() == ' ')) last.pop_back();
  constexpr std::size_t kMax = 160;
  if (last.size() > kMax) last = last.substr(0, kMax - 3) + "...";
  return last;
}

std::optional<nlohmann::json> readJson(const fs::path& file, std::string& reason) {
  if (!fs::is_regular_file(file)) {
    reason = "no " + file.filename().string();
    return std::nullopt;
  }
  try {
    return nlohmann::json::parse(core::readFile(file));
  } catch (const std::exception&) {
    reason = file.filename().string() + " is not valid JSON";
    return std::nullopt;
  }
}

// Why the recorded process exit is a failure, or empty.
std::string exitFailure(const fs::path& run_dir) {
  std::string unused;
  const auto status = readJson(run_dir / kRunStatusFile, unused);
  if (!status || !status->is_object()) return {};  // run elsewhere (a job runner): outputs decide
  if (status->contains("error")) return (*status)["error"].get<std::string>();
  const int sig = status->value("signal", 0);
  if (sig != 0) return fmt::format("killed by signal {}", sig);
  const int code = status->value("exit_code", 0);
  if (code == 130) return "interrupted";
  if (code != 0) return fmt::format("exit code {}", code);
  return {};
}

int decimals(Format f) {
  switch (f) {
    case Format::kPercent: return 1;
    case Format::kCount: return 1;
    case Format::kDecimal: return 1;
    case Format::kMeters: return 3;
    case Format::kSeconds: return 1;
  }
  return 1;
}

std::string formatNumber(double v, Format f, bool integral) {
  if (f == Format::kPercent) return fmt::format("{:.1f}", v * 100.0);
  if (f == Format::kCount && integral) return fmt::format("{:.0f}", v);
  return fmt::format("{:.{}f}", v, decimals(f));
}

// The mean as printed, for ranking: ties in the table are ties in the ranking.
long long displayKey(double mean, Format f) {
  const double scale = std::pow(10.0, decimals(f)) * (f == Format::kPercent ? 100.0 : 1.0);
  return std::llround(mean * scale);
}

std::string uniqueReasons(const std::vector<std::pair<std::uint64_t, std::string>>& failed) {
  std::vector<std::string> reasons;
  for (const auto& [seed, r] : failed)
    if (std::find(reasons.begin(), reasons.end(), r) == reasons.end()) reasons.push_back(r);
  return fmt::format("{}", fmt::join(reasons, "; "));
}

void finishCell(TableCell& c, Format f) {
  if (c.not_applicable) {
    c.text = "–";
    return;
  }
  if (!c.values.empty()) {
    const double n = static_cast<double>(c.values.size());
    double sum = 0.0;
    for (const double v : c.values) sum += v;
    const double mean = sum / n;
    double ss = 0.0;
    for (const double v : c.values) ss += (v - mean) * (v - mean);
    c.mean = mean;
    c.stddev = c.values.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  }
  const std::string unit = f == Format::kPercent ? "%" : "";
  if (!c.mean) {
    c.text = c.failed.empty() ? "n/a" : "failed (" + uniqueReasons(c.failed) + ")";
    return;
  }
  const bool integral = c.values.size() == 1;
  c.text = formatNumber(*c.mean, f, integral);
  if (c.values.size() > 1) c.text += " ± " + formatNumber(*c.stddev, f, false);
  c.text += unit;
  if (!c.failed.empty())
    c.text += fmt::format(" ({} of {} failed: {})", c.failed.size(), c.runs, uniqueReasons(c.failed));
}

void markBest(std::vector<TableCell>& row, const std::vector<std::string>& columns,
              const MetricRow& def) {
  if (def.better == Better::kNone) return;
  std::vector<std::size_t> ranked;
  for (std::size_t c = 0; c < row.size(); ++c)
    if (columns[c] != kExhaustiveColumn && row[c].mean) ranked.push_back(c);
  if (ranked.size() < 2) return;
  long long best = displayKey(*row[ranked.front()].mean, def.format);
  for (const std::size_t c : ranked) {
    const long long k = displayKey(*row[c].mean, def.format);
    best = def.better == Better::kHigher ? std::max(best, k) : std::min(best, k);
  }
  for (const std::size_t c : ranked) row[c].best = displayKey(*row[c].mean, def.format) == best;
}

const char* betterName(Better b) {
  switch (b) {
    case Better::kHigher: return "higher";
    case Better::kLower: return "lower";
    case Better::kNone: return "none";
  }
  return "none";
}

SceneTable buildScene(const std::string& scene, const std::vector<RunResult>& results) {
  SceneTable t;
  t.scene = scene;
  std::set<std::uint64_t> seeds;
  for (const auto& r : results) {
    if (r.run.scene != scene) continue;
    t.runs.push_back(r);
    if (std::find(t.columns.begin(), t.columns.end(), r.run.planner) == t.columns.end())
      t.columns.push_back(r.run.planner);
    if (!r.run.exhaustive()) {
      seeds.insert(r.run.seed);
      t.budget_s = r.run.budget_s;
    }
  }
  t.seeds.assign(seeds.begin(), seeds.end());
  for (const auto& def : tableRows()) {
    std::vector<TableCell> row(t.columns.size());
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      TableCell& cell = row[c];
      cell.not_applicable = def.exploration_only && t.columns[c] == kExhaustiveColumn;
      for (const auto& r : t.runs) {
        if (r.run.planner != t.columns[c]) continue;
        ++cell.runs;
        if (!r.ok) {
          cell.failed.emplace_back(r.run.seed, r.reason);
          continue;
        }
        const nlohmann::json& doc = def.source == "summary" ? r.summary : r.metrics;
        const auto v = lookup(doc, def.key);
        const bool valid = def.valid_if.empty() || lookup(r.metrics, def.valid_if).value_or(0) > 0;
        if (v && valid) cell.values.push_back(*v);
      }
      finishCell(cell, def.format);
    }
    markBest(row, t.columns, def);
    t.cells.push_back(std::move(row));
  }
  return t;
}

std::string markdownRunList(const SceneTable& t) {
  std::string md = "| run | seed | status | stop | simulated (s) | wall (s) | decision (s) |\n"
                   "|---|---|---|---|---|---|---|\n";
  for (const auto& r : t.runs) {
    const auto num = [&](const char* key) {
      const auto v = lookup(r.summary, key);
      return v ? fmt::format("{:.1f}", *v) : std::string("–");
    };
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.run.planner, r.run.seed,
                      r.ok ? "ok" : "failed (" + r.reason + ")",
                      r.summary.value("stop_reason", std::string("–")), num("sim_time_s"),
                      num("wall_time_s"), r.run.exhaustive() ? "–" : num("decision_time_s"));
  }
  return md;
}

}  // namespace

RunResult readRunResult(const fs::path& dir, const CompareRun& run) {
  RunResult r;
  r.run = run;
  const fs::path run_dir = dir / run.out;
  std::string reason = exitFailure(run_dir);
  std::string missing;
  const auto metrics = readJson(run_dir / "metrics.json", missing);
  const auto summary = metrics ? readJson(run_dir / "summary.json", missing) : std::nullopt;
  if (metrics) r.metrics = *metrics;
  if (summary) r.summary = *summary;
  if (reason.empty() && !missing.empty()) reason = missing;
  if (reason.empty() && r.summary.value("stop_reason", std::string()) == "interrupted")
    reason = "interrupted";
  if (!reason.empty()) {
    // The log's last line says why a process failed; after a clean exit it is only the summary.
    const bool process_failed = !exitFailure(run_dir).empty() || !fs::exists(run_dir / kRunStatusFile);
    const std::string last = lastLogLine(run_dir / kRunLogFile);
    if (process_failed && !last.empty() && reason != "interrupted") reason += ": " + last;
    r.reason = reason;
    return r;
  }
  r.ok = true;
  return r;
}

const std::vector<MetricRow>& tableRows() {
  using F = Format;
  static const std::vector<MetricRow> rows = {
      {"Rooms layer", "Node precision", "metrics", "rooms.precision", Better::kHigher, F::kPercent, "", false},
      {"Rooms layer", "Node coverage", "metrics", "rooms.coverage", Better::kHigher, F::kPercent, "", false},
      {"Rooms layer", "Node recall", "metrics", "rooms.recall", Better::kHigher, F::kPercent, "", false},
      {"Rooms layer", "Connectivity precision", "metrics", "rooms.connectivity_precision",
       Better::kHigher, F::kPercent, "", false},
      {"Rooms layer", "Connectivity recall", "metrics", "rooms.connectivity_recall", Better::kHigher,
       F::kPercent, "", false},
      {"Places layer", "Number of places", "metrics", "places.count", Better::kNone, F::kCount, "", false},
      {"Places layer", "Number of edges", "metrics", "places.edges", Better::kNone, F::kCount, "", false},
      {"Places layer", "Average node degree", "metrics", "places.avg_degree", Better::kHigher,
       F::kDecimal, "", false},
      {"Places layer", "Places disconnected", "metrics", "places.disconnected_fraction",
       Better::kLower, F::kPercent, "places.count", false},
      {"Places layer", "Disconnected clusters > 5", "metrics", "places.clusters_gt5", Better::kLower,
       F::kCount, "places.count", false},
      {"Places layer", "Places outside scene", "metrics", "places.outside_fraction", Better::kLower,
       F::kPercent, "places.count", false},
      {"Places layer", "Paths found", "metrics", "places.paths_found", Better::kHigher, F::kPercent, "", false},
      {"Places layer", "Length shortest path (m)", "metrics", "places.mean_shortest_path_m",
       Better::kNone, F::kDecimal, "places.paths_found", false},
      {"Objects layer", "Number of objects", "metrics", "objects.count", Better::kNone, F::kCount, "", false},
      {"Objects layer", "Precision", "metrics", "objects.precision", Better::kHigher, F::kPercent, "", false},
      {"Objects layer", "Coverage", "metrics", "objects.coverage", Better::kHigher, F::kPercent, "", false},
      {"Objects layer", "Recall", "metrics", "objects.recall", Better::kHigher, F::kPercent, "", false},
      {"Objects layer", "Average error (m)", "metrics", "objects.mean_error_m", Better::kLower,
       F::kMeters, "objects.matched", false},
      {"Objects layer", "Maximum error (m)", "metrics", "objects.max_error_m", Better::kLower,
       F::kMeters, "objects.matched", false},
      {"Decision-making time (s)", "Decision CPU time (s)", "summary", "decision_time_s",
       Better::kLower, F::kSeconds, "", true},
      // A strategy's own map upkeep per frame (SSMI's semantic octree), not ranked: the
      // published comparisons time the decision only; shown so that nothing is hidden.
      {"Decision-making time (s)", "Own map upkeep CPU (s)", "summary", "planner_upkeep_time_s",
       Better::kNone, F::kSeconds, "", true},
      // Decision time without the map work a published system does outside its decision
      // (SSMI's 2D projection, done by its mapping node after every cloud; here at decisions).
      {"Decision-making time (s)", "Decision CPU without own map work (s)", "summary",
       "decision_time_excluding_map_s", Better::kLower, F::kSeconds, "", true},
      {"Run", "Simulated time (s)", "summary", "sim_time_s", Better::kNone, F::kSeconds, "", false},
  };
  return rows;
}

ComparisonTable buildComparisonTable(const std::vector<RunResult>& results) {
  ComparisonTable table;
  std::vector<std::string> scenes;
  for (const auto& r : results) {
    if (table.profile.empty()) table.profile = r.run.profile;
    if (std::find(scenes.begin(), scenes.end(), r.run.scene) == scenes.end())
      scenes.push_back(r.run.scene);
  }
  for (const auto& name : compareProfileNames())
    if (name == table.profile) table.profile_overrides = compareProfile(name).overrides;
  for (const auto& s : scenes) table.scenes.push_back(buildScene(s, results));
  return table;
}

std::string renderMarkdown(const ComparisonTable& table) {
  std::string md = "# dsgx compare\n\n";
  md += fmt::format("Profile **{}**", table.profile.empty() ? "?" : table.profile);
  if (!table.profile_overrides.empty())
    md += fmt::format(" (`--set {}`)", fmt::join(table.profile_overrides, " --set "));
  md += ". Every run has the same sensor, start pose (the scene's ground truth) and budget of "
        "simulated navigation time. Cells: mean ± sample standard deviation over the seeds; the "
        "best planner of each row in **bold** (higher precision, coverage, recall, degree and "
        "paths found; lower errors, disconnected and outside places and decision time). The "
        "exhaustive tour is one deterministic run, the ceiling, and is not ranked. Decision time "
        "is the deciding thread's CPU time in plan() and the re-plan polls; own map upkeep is "
        "its CPU time in a strategy's per-frame map update (SSMI's semantic octree; zero for "
        "planners that read only the shared front end and DSG). Decision time without own map "
        "work leaves out the map work a published system does outside its decision and dsgx "
        "does at the decision (SSMI's octree projected onto its 2D grid: the published mapping "
        "node publishes that grid after every cloud).\n";
  for (const auto& t : table.scenes) {
    md += fmt::format("\n## {} (budget {:g} s simulated, seeds {})\n\n", t.scene, t.budget_s,
                      fmt::join(t.seeds, ", "));
    md += "| Layer | Metric |";
    for (const auto& c : t.columns) md += " " + c + " |";
    md += "\n|---|---|";
    for (std::size_t c = 0; c < t.columns.size(); ++c) md += "---|";
    md += "\n";
    std::string last_group;
    for (std::size_t r = 0; r < tableRows().size(); ++r) {
      const MetricRow& def = tableRows()[r];
      md += fmt::format("| {} | {} |", def.group == last_group ? "" : def.group, def.label);
      last_group = def.group;
      for (const auto& cell : t.cells[r])
        md += " " + (cell.best ? "**" + cell.text + "**" : cell.text) + " |";
      md += "\n";
    }
    md += "\nRuns:\n\n" + markdownRunList(t);
  }
  return md;
}

nlohmann::json tableToJson(const ComparisonTable& table) {
  nlohmann::json j = {{"profile", table.profile},
                      {"profile_overrides", table.profile_overrides},
                      {"statistic", "mean and sample standard deviation over seeds"},
                      {"scenes", nlohmann::json::array()}};
  for (const auto& t : table.scenes) {
    nlohmann::json s = {{"scene", t.scene}, {"budget_s", t.budget_s}, {"seeds", t.seeds},
                        {"columns", t.columns}, {"rows", nlohmann::json::array()},
                        {"runs", nlohmann::json::array()}};
    for (std::size_t r = 0; r < tableRows().size(); ++r) {
      const MetricRow& def = tableRows()[r];
      nlohmann::json cells = nlohmann::json::object();
      for (std::size_t c = 0; c < t.columns.size(); ++c) {
        const TableCell& cell = t.cells[r][c];
        nlohmann::json failed = nlohmann::json::array();
        for (const auto& [seed, reason] : cell.failed) failed.push_back({{"seed", seed}, {"reason", reason}});
        cells[t.columns[c]] = {{"n", cell.values.size()}, {"runs", cell.runs},
                               {"values", cell.values},
                               {"mean", cell.mean ? nlohmann::json(*cell.mean) : nlohmann::json()},
                               {"std", cell.stddev ? nlohmann::json(*cell.stddev) : nlohmann::json()},
                               {"failed", failed}, {"best", cell.best},
                               {"not_applicable", cell.not_applicable}, {"text", cell.text}};
      }
      s["rows"].push_back({{"group", def.group}, {"metric", def.label}, {"source", def.source},
                           {"key", def.key}, {"better", betterName(def.better)}, {"cells", cells}});
    }
    for (const auto& r : t.runs)
      s["runs"].push_back({{"planner", r.run.planner}, {"seed", r.run.seed}, {"ok", r.ok},
                           {"reason", r.reason}, {"out", r.run.out}, {"command", r.run.commandLine()},
                           {"stop_reason", r.summary.value("stop_reason", std::string())},
                           {"sim_time_s", r.summary.value("sim_time_s", 0.0)},
                           {"wall_time_s", r.summary.value("wall_time_s", 0.0)}});
    j["scenes"].push_back(s);
  }
  return j;
}

void writeComparisonTable(const fs::path& dir, const ComparisonTable& table) {
  core::writeFileAtomic(dir / "table.md", renderMarkdown(table));
  core::writeFileAtomic(dir / "table.json", tableToJson(table).dump(2) + "\n");
}

}  // namespace dsgx::app
