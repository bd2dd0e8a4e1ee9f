#pragma once
// Scene files dsgx writes and the bundled scene set.
//
// Bundled scenes live in `scenes/` as `<name>.glb` (one node per instance, named
// "<class>|<source name>", base colour as material) beside `<name>.gt.json`, and are listed
// in `scenes/index.json` ({"default": NAME, "scenes": [{"name", "source", "description"}]}).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/mesh/importer.h"

namespace dsgx::mesh {

// Writes a binary glTF (y-up, metres, as glTF requires) atomically.
void writeSceneGlb(const Scene& scene, const std::filesystem::path& path);

struct BundledScene {
  std::string name;
  std::filesystem::path glb;
  std::filesystem::path ground_truth;
  std::string source;       // where it came from (e.g. "sweethome3d:Studio.xml")
  std::string description;
  bool is_default = false;
  // Exploration budget of simulated time for this scene [s] (index.json "budget_s"); the
  // thesis's 30 minutes unless the scene is small enough to need less. 0 = not given.
  double budget_s = 0.0;
};

// The scenes listed in `<scenes_dir>/index.json`; default dir: this source tree's scenes/.
std::vector<BundledScene> bundledScenes(const std::filesystem::path& scenes_dir = {});
std::optional<BundledScene> findBundledScene(const std::string& name,
                                             const std::filesystem::path& scenes_dir = {});
std::filesystem::path bundledScenesDir();

// A bundled scene name or a file path. Imports it and, when `<stem>.gt.json` stands beside
// the file (or the bundled entry names one), reads its ground truth instead of deriving it.
Scene loadScene(const std::string& name_or_path, const ImportConfig& config);

}  // namespace dsgx::mesh
