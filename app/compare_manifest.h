#pragma once
// `dsgx compare`'s plan: one independent process per (scene, planner, seed) plus the exhaustive
// tour per scene, each described by one line of DIR/manifest.jsonl — the exact command line, its
// output folder (relative to DIR) and what it measures — so that the local process pool, or a
// cluster's job runner, can execute the same lines and `dsgx compare --collect DIR` can read
// the results back without any other state.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dsgx::app {

// The column name of the exhaustive ground-truth tour (`dsgx map --tour`).
inline constexpr const char* kExhaustiveColumn = "exhaustive";
inline constexpr const char* kManifestFile = "manifest.jsonl";

// A named set of configuration overrides applied to every run of a comparison, before the
// user's own --set (so those win). `quick` is the README's profile; `full` is the thesis's
// protocol (Section 7.5: 640x480, 30 simulated minutes, 3 seeds).
struct CompareProfile {
  std::string name;
  std::vector<std::string> overrides;     // --set key=value, in order
  std::optional<double> budget_s;         // unset: each scene's own budget (scenes/index.json)
  std::uint32_t default_seeds = 1;
};

// Throws InputError naming --profile for an unknown name.
CompareProfile compareProfile(const std::string& name);
std::vector<std::string> compareProfileNames();

struct CompareRun {
  std::string scene;
  std::string planner;   // an exploration planner's name, or kExhaustiveColumn
  std::uint64_t seed = 0;
  double budget_s = 0.0; // simulated seconds (the exhaustive tour ignores it: it ends itself)
  std::string profile;
  std::string out;       // output folder relative to the comparison folder: scene/planner/seed
  std::vector<std::string> argv;  // the exact command, argv[0] = the dsgx binary
  // The command as the manifest line wrote it, when argv was re-anchored (anchoredAt); an
  // older run_status.json (without portable_command) recording it also counts as this run's.
  std::string manifest_command;

  bool exhaustive() const { return planner == kExhaustiveColumn; }
  // This run with its `--out` argument pointing at DIR/out: a comparison folder that was
  // copied or moved (or fetched from a cluster) then runs into itself, not into the folder
  // the manifest was planned in. Throws InputError when argv has no `--out` value.
  CompareRun anchoredAt(const std::filesystem::path& dir) const;
  // argv joined into one POSIX shell line (single-quoted where needed).
  std::string commandLine() const;
  // commandLine() with every --out value replaced by `out` (relative to the comparison
  // folder): the same for this run wherever its folder is, so a finished run is recognised
  // after the folder was copied, moved or reached through another path.
  std::string portableCommand() const;
  nlohmann::json toJson() const;
  // Throws InputError naming `where` (file:line) on a malformed line.
  static CompareRun fromJson(const nlohmann::json& j, const std::string& where);
};

struct ComparePlanRequest {
  std::vector<std::string> scenes;
  std::vector<std::string> planners;
  std::uint32_t seeds = 1;
  std::map<std::string, double> budget_s;  // per scene
  CompareProfile profile;
  std::string dsgx_exe;                     // absolute path of the binary to run
  std::filesystem::path out_dir;            // absolute: the commands write there
  std::vector<std::string> global_args;     // passed before the subcommand (--config, --set, ...)
};

// Per scene: the exhaustive tour, then every planner x seed, in the order given.
std::vector<CompareRun> planComparison(const ComparePlanRequest& request);

// DIR/manifest.jsonl, one run per line (written atomically).
void writeManifest(const std::filesystem::path& dir, const std::vector<CompareRun>& runs);
// Throws InputError naming `option` (the command-line option that gave DIR) when DIR has no
// manifest or an empty one, and file:line on a bad line. With `anchor` (for runs to be
// started: --resume) every run comes back anchored at DIR (CompareRun::anchoredAt), whatever
// folder the manifest was planned in.
std::vector<CompareRun> readManifest(const std::filesystem::path& dir,
                                     const std::string& option = "--collect", bool anchor = false);

// The folder name of a scene in the comparison: a bundled scene's name, or a scene file's stem.
std::string sceneKey(const std::string& scene);

// Single-quotes `arg` for a POSIX shell unless it is made of safe characters only.
std::string shellQuote(const std::string& arg);

}  // namespace dsgx::app
