#include "compare_plots.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

// The value of a step curve (t, y) at time `t`: the last sample at or before it, the first
// before the curve starts.
double valueAt(const std::vector<double>& ts, const std::vector<double>& ys, double t) {
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  if (it == ts.begin()) return ys.front();
  return ys[static_cast<std::size_t>(it - ts.begin()) - 1];
}

}  // namespace

std::optional<CoverageCurve> readCoverageCsv(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) return std::nullopt;
  std::string line;
  if (!std::getline(in, line) || line.rfind("t_s,observed_volume_m3,objects,rooms", 0) != 0)
    return std::nullopt;
  CoverageCurve c;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    double v[4];
    char comma = 0;
    row >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
    if (!row) return std::nullopt;
    if (!c.t_s.empty() && v[0] < c.t_s.back()) return std::nullopt;  // times must not go back
    c.t_s.push_back(v[0]);
    c.observed_volume_m3.push_back(v[1]);
    c.objects.push_back(v[2]);
    c.rooms.push_back(v[3]);
  }
  return c;
}

CoverageCurve meanCoverage(const std::vector<CoverageCurve>& curves) {
  CoverageCurve out;
  std::vector<const CoverageCurve*> used;
  for (const auto& c : curves)
    if (!c.t_s.empty()) used.push_back(&c);
  if (used.empty()) return out;
  out.name = used.front()->name;
  for (const auto* c : used) out.t_s.insert(out.t_s.end(), c->t_s.begin(), c->t_s.end());
  std::sort(out.t_s.begin(), out.t_s.end());
  out.t_s.erase(std::unique(out.t_s.begin(), out.t_s.end()), out.t_s.end());
  const double n = static_cast<double>(used.size());
  for (const double t : out.t_s) {
    double objects = 0, rooms = 0, volume = 0;
    for (const auto* c : used) {
      objects += valueAt(c->t_s, c->objects, t);
      rooms += valueAt(c->t_s, c->rooms, t);
      volume += valueAt(c->t_s, c->observed_volume_m3, t);
    }
    out.objects.push_back(objects / n);
    out.rooms.push_back(rooms / n);
    out.observed_volume_m3.push_back(volume / n);
  }
  return out;
}

std::vector<fs::path> writeComparisonPlots(const fs::path& dir, const ComparisonTable& table) {
  std::vector<fs::path> written;
  for (const auto& scene : table.scenes) {
    std::vector<CoverageCurve> curves;
    for (const auto& column : scene.columns) {
      std::vector<CoverageCurve> seeds;
      for (const auto& r : scene.runs)
        if (r.run.planner == column && r.ok)
          if (auto c = readCoverageCsv(dir / r.run.out / "coverage.csv")) seeds.push_back(std::move(*c));
      CoverageCurve mean = meanCoverage(seeds);
      mean.name = seeds.size() > 1 ? fmt::format("{} (mean of {} seeds)", column, seeds.size())
                                   : column;
      if (seeds.empty()) mean.name += " (no coverage: failed)";
      curves.push_back(std::move(mean));
    }
    const fs::path png = dir / sceneKey(scene.scene) / "coverage.png";
    writeCoverageComparison(curves, scene.scene, png);
    written.push_back(png);
  }
  return written;
}

}  // namespace dsgx::app
