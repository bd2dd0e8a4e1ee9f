#include "compare_manifest.h"

#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dsgx/core/error.h"
#include "dsgx/core/io.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

std::string formatBudget(double s) { return fmt::format("{:g}", s); }

std::vector<std::string> profileArgs(const CompareProfile& p) {
  std::vector<std::string> out;
  for (const auto& o : p.overrides) {
    out.push_back("--set");
    out.push_back(o);
  }
  return out;
}

CompareRun makeRun(const ComparePlanRequest& r, const std::string& scene, const std::string& planner,
                   std::uint64_t seed) {
  CompareRun run;
  run.scene = scene;
  run.planner = planner;
  run.seed = seed;
  run.budget_s = r.budget_s.at(scene);
  run.profile = r.profile.name;
  run.out = (fs::path(sceneKey(scene)) / planner / std::to_string(seed)).generic_string();
  const std::string out_abs = (r.out_dir / run.out).string();
  run.argv.push_back(r.dsgx_exe);
  for (const auto& a : profileArgs(r.profile)) run.argv.push_back(a);
  for (const auto& a : r.global_args) run.argv.push_back(a);
  if (run.exhaustive()) {
    run.argv.insert(run.argv.end(), {"map", "--scene", scene, "--tour", "--seed",
                                     std::to_string(seed), "--out", out_abs});
  } else {
    run.argv.insert(run.argv.end(), {"explore", "--scene", scene, "--planner", planner, "--seed",
                                     std::to_string(seed), "--budget-s", formatBudget(run.budget_s),
                                     "--out", out_abs});
  }
  return run;
}

}  // namespace

CompareProfile compareProfile(const std::string& name) {
  if (name == "quick")
    // A quarter of the pixels at 2 frames per simulated second (the tour too), each scene's own
    // budget: the README's table within hours on two cores.
    return {"quick",
            {"sensor.camera.width_px=320", "sensor.camera.height_px=240", "agent.frame_rate_hz=2",
             "tour.frame_rate_hz=2"},
            std::nullopt,
            1};
  if (name == "full")
    // The thesis's protocol: 640x480 RGB-D, 30 minutes of navigation, 3 seeds.
    return {"full", {"sensor.camera.width_px=640", "sensor.camera.height_px=480"}, 1800.0, 3};
  throw InputError(fmt::format("--profile '{}': unknown profile (available: {})", name,
                               fmt::join(compareProfileNames(), ", ")));
}

std::vector<std::string> compareProfileNames() { return {"quick", "full"}; }

std::string sceneKey(const std::string& scene) {
  const fs::path p(scene);
  return p.has_parent_path() || p.has_extension() ? p.stem().string() : scene;
}

std::string shellQuote(const std::string& arg) {
  const bool safe = !arg.empty() && arg.find_first_not_of(
                                        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=./:,@%") == std::string::npos;
  if (safe) return arg;
  std::string out = "'";
  for (const char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string CompareRun::commandLine() const {
  std::string line;
  for (const auto& a : argv) line += (line.empty() ? "" : " ") + shellQuote(a);
  return line;
}

namespace {

// `run` with every --out value set to `value`; nullopt when argv has no --out value.
std::optional<CompareRun> withOut(const CompareRun& run, const std::string& value) {
  CompareRun r = run;
  bool found = false;
  for (std::size_t i = 0; i + 1 < r.argv.size(); ++i)
    if (r.argv[i] == "--out") {
      r.argv[i + 1] = value;
      found = true;
    }
  if (!found) return std::nullopt;
  return r;
}

}  // namespace

std::string CompareRun::portableCommand() const {
  const auto r = withOut(*this, out);
  return r ? r->commandLine() : commandLine();
}

nlohmann::json CompareRun::toJson() const {
  return {{"scene", scene},     {"planner", planner}, {"seed", seed},
          {"budget_s", budget_s}, {"profile", profile}, {"out", out},
          {"command", commandLine()}, {"argv", argv}};
}

CompareRun CompareRun::fromJson(const nlohmann::json& j, const std::string& where) {
  try {
    CompareRun r;
    r.scene = j.at("scene").get<std::string>();
    r.planner = j.at("planner").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.budget_s = j.at("budget_s").get<double>();
    r.profile = j.at("profile").get<std::string>();
    r.out = j.at("out").get<std::string>();
    r.argv = j.at("argv").get<std::vector<std::string>>();
    if (r.scene.empty() || r.planner.empty() || r.out.empty() || r.argv.empty())
      throw InputError("empty scene, planner, out or argv");
    if (fs::path(r.out).is_absolute() || r.out.find("..") != std::string::npos)
      throw InputError(fmt::format("out '{}' must be relative to the comparison folder", r.out));
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  }
}

CompareRun CompareRun::anchoredAt(const fs::path& dir) const {
  auto r = withOut(*this, (dir / out).string());
  if (!r) throw InputError(fmt::format("run {}: its argv has no --out value", out));
  r->manifest_command = commandLine();
  return *r;
}

std::vector<CompareRun> planComparison(const ComparePlanRequest& request) {
  std::vector<CompareRun> runs;
  for (const auto& scene : request.scenes) {
    runs.push_back(makeRun(request, scene, kExhaustiveColumn, 0));
    for (const auto& planner : request.planners)
      for (std::uint64_t seed = 0; seed < request.seeds; ++seed)
        runs.push_back(makeRun(request, scene, planner, seed));
  }
  return runs;
}

void writeManifest(const fs::path& dir, const std::vector<CompareRun>& runs) {
  std::string text;
  for (const auto& r : runs) text += r.toJson().dump() + "\n";
  core::writeFileAtomic(dir / kManifestFile, text);
}

std::vector<CompareRun> readManifest(const fs::path& dir, const std::string& option, bool anchor) {
  const fs::path file = dir / kManifestFile;
  if (!fs::is_regular_file(file))
    throw InputError(fmt::format("{} {}: no {} there (write one with `dsgx compare --plan "
                                 "--out {}`)", option, dir.string(), kManifestFile, dir.string()));
  std::istringstream in(core::readFile(file));
  std::vector<CompareRun> runs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("{}:{}", file.string(), n);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: {}", where, e.what()));
    }
    const CompareRun run = CompareRun::fromJson(j, where);
    if (!anchor) {
      runs.push_back(run);
      continue;
    }
    try {
      runs.push_back(run.anchoredAt(dir));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", where, e.what()));
    }
  }
  if (runs.empty()) throw InputError(fmt::format("{} {}: {} lists no run", option, dir.string(), file.string()));
  return runs;
}

}  // namespace dsgx::app
