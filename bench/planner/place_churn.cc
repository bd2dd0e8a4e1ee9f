// A development tool for the places layer's churn under re-extraction: replays a run's camera
// trajectory (trajectory.tum of `dsgx explore` or `dsgx map`) through the mapping session (the
// exploration's sensor, front end and DSG stages) and follows every place id from frame to
// frame. The planner's caches are keyed by place voxels, so a place that keeps its id but moves
// by one voxel costs it as much as a new place.
//
//   place_churn SCENE TRAJECTORY.tum [section.key=value ...]
//
// Keys are SessionConfig keys (`dsg.places.compression_distance_m=0.4`). Prints, over all
// frames: place-frames (a place present after a frame), moves of kept ids by one voxel
// (Chebyshev distance 1 on the voxel grid) and by more, oscillations (a move back to the voxel
// the place left on its previous move: A -> B -> A), new and removed ids, and the final count.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/core/config.h"
#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/index.h"

namespace dsgx {
namespace {

std::vector<builder::TrajectorySample> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("place_churn: cannot read " + path);
  std::vector<builder::TrajectorySample> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double v[8];
    for (double& x : v) s >> x;
    if (!s) throw InputError("place_churn: bad line in " + path + ": " + line);
    builder::TrajectorySample t;
    t.t_s = v[0];
    t.T_world_sensor.linear() = Eigen::Quaterniond(v[7], v[4], v[5], v[6]).normalized().toRotationMatrix();
    t.T_world_sensor.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(t);
  }
  return out;
}

// "a.b.c=value" -> j["a"]["b"]["c"] = value (parsed as JSON, else kept as a string).
void setKey(nlohmann::json& j, const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos) throw InputError("place_churn: expected key=value, got " + arg);
  std::string key = arg.substr(0, eq);
  const std::string value = arg.substr(eq + 1);
  for (char& c : key)
    if (c == '.') c = '/';
  const nlohmann::json parsed = nlohmann::json::parse(value, nullptr, false);
  j[nlohmann::json::json_pointer("/" + key)] = parsed.is_discarded() ? nlohmann::json(value) : parsed;
}

struct Track {
  places::GlobalIndex voxel;
  std::optional<places::GlobalIndex> left;  // the voxel the place left on its last move
};

int run(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: place_churn SCENE TRAJECTORY.tum [key=value ...]\n";
    return 2;
  }
  const mesh::Scene scene = mesh::loadScene(argv[1], mesh::ImportConfig{});
  const auto poses = readTum(argv[2]);
  builder::SessionConfig config;
  config.dsg.footprint.radius_m = scene.ground_truth.robot.radius_m;
  nlohmann::json overrides = nlohmann::json::object();
  for (int i = 3; i < argc; ++i) setKey(overrides, argv[i]);
  config::loadConfig(config, overrides);
  builder::MappingSession session(scene, builder::explorationSensorDefaults(), config);
  const places::GridGeometry geo{config.front_end.map.voxel_size_m, 8};

  std::map<dsg::NodeId, Track> tracks;
  std::size_t place_frames = 0, one_voxel = 0, farther = 0, oscillations = 0, added = 0, removed = 0;
  for (const auto& pose : poses) {
    session.processPose(pose.T_world_sensor, builder::robotPoseOf(pose.T_world_sensor), pose.t_s);
    const dsg::SceneGraph& graph = session.dsg().graph();
    std::map<dsg::NodeId, Track> now;
    for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
      const places::GlobalIndex v = geo.globalIndexOf(graph.getNode(id).attributes().position);
      Track t{v, std::nullopt};
      if (const auto it = tracks.find(id); it != tracks.end()) {
        t.left = it->second.left;
        if (!(it->second.voxel == v)) {
          const places::GlobalIndex d = v - it->second.voxel;
          const int cheb = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
          ++(cheb == 1 ? one_voxel : farther);
          if (it->second.left && *it->second.left == v) ++oscillations;
          t.left = it->second.voxel;
        }
      } else {
        ++added;
      }
      now.emplace(id, t);
    }
    for (const auto& [id, t] : tracks)
      if (!now.count(id)) ++removed;
    place_frames += now.size();
    tracks = std::move(now);
  }
  std::printf("%zu frames, %zu place-frames, final places %zu\n", poses.size(), place_frames,
              tracks.size());
  std::printf("kept ids moved by one voxel: %zu, by more: %zu, back to the voxel left on the "
              "previous move (A->B->A): %zu; new ids %zu, removed %zu\n",
              one_voxel, farther, oscillations, added, removed);
  return 0;
}

}  // namespace
}  // namespace dsgx

int main(int argc, char** argv) {
  try {
    return dsgx::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
