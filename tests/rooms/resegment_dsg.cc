// rooms_resegment: re-segments the places layer of a dsg.json offline and scores the rooms
// against the scene's ground truth with dsgx's own metrics (eval::evaluateRooms), to compare
// room rules on the places graphs that real runs produced without re-running them.
//
//   rooms_resegment GT.json DSG.json [MESH.ply] [--set key=value ...] [--verbose] [--no-probe]
//   rooms_resegment --office SEED [--set ...]   (the oracle's generated 300 m² office; its
//                   generated mesh is the passage probe unless --no-probe)
//   rooms_resegment --footprint GT.json [--set ...]   (places on GT.json's footprint)
//
// Keys are those of RoomsConfig (e.g. plateau_rule=persistence). The rooms and building
// layers of the file are dropped first; one full RoomFinder update then rebuilds them. The
// mesh (for the explored-region recall) is MESH.ply, else the DSG's own mesh, else none; it is
// also the geometry behind the passages (rooms::MeshPassageProbe, 5 cm cells) unless
// --no-probe (clearance only, as RoomFinder without a probe).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/core/error.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/eval/ply_reader.h"
#include "dsgx/mesh/ground_truth.h"
#include "dsgx/mesh/office_generator.h"
#include "dsgx/rooms/passage_probe.h"
#include "dsgx/rooms/room_finder.h"
#include "place_fixtures.h"

namespace {

using namespace dsgx;

void printRooms(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt) {
  for (dsg::NodeId room : graph.nodeIds(dsg::layout::kRoomLayer)) {
    std::map<std::string, std::size_t> in_room;
    const auto children = graph.children(room);
    for (dsg::NodeId p : children) {
      const Eigen::Vector3d& x = graph.getNode(p).attributes().position;
      std::string name = "-";
      for (const auto& r : gt.rooms)
        if (mesh::pointInPolygon(r.polygon, x.head<2>())) {
          name = r.label + (r.counted ? "" : "*");
          break;
        }
      ++in_room[name];
    }
    std::printf("  %s: %zu places:", dsg::symbolName(room).c_str(), children.size());
    for (const auto& [name, n] : in_room) std::printf(" %s %zu", name.c_str(), n);
    std::printf("\n");
  }
}

int score(dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
          const std::optional<eval::ObservedMesh>& observed_mesh, const nlohmann::json& overrides,
          bool verbose, bool use_probe, const eval::ObservedMesh* probe_mesh = nullptr);

// Every triangle of the scene (the generated office's walls, doors' lintels, furniture).
eval::ObservedMesh sceneMesh(const mesh::Scene& scene) {
  eval::ObservedMesh out;
  for (const mesh::Instance& instance : scene.instances()) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (const Eigen::Vector3f& v : instance.vertices) out.vertices.push_back(v.cast<double>());
    for (const Eigen::Vector3i& t : instance.triangles)
      out.faces.push_back({base + static_cast<std::uint32_t>(t.x()),
                           base + static_cast<std::uint32_t>(t.y()),
                           base + static_cast<std::uint32_t>(t.z())});
  }
  return out;
}

// The footprint's places all sit at one height; a GVD place is at least its clearance above the
// floor, so lift them to it: the floor estimate under them (PlaceGraph::floorHeight, what the
// probe's jamb heights are measured from) is then the floor, z = 0.
void liftPlacesToTheirClearance(dsg::SceneGraph& graph) {
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    dsg::NodeAttributes& attrs = graph.getNode(id).attributes();
    if (const auto* place = dynamic_cast<const dsg::PlaceNodeAttributes*>(&attrs))
      attrs.position.z() = std::max(attrs.position.z(), place->distance);
  }
}

int run(int argc, char** argv) {
  std::vector<std::string> positional;
  nlohmann::json overrides = nlohmann::json::object();
  bool verbose = false;
  bool use_probe = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--set" && i + 1 < argc)
      config::applyOverride(overrides, argv[++i]);
    else if (arg == "--verbose")
      verbose = true;
    else if (arg == "--no-probe")
      use_probe = false;
    else
      positional.push_back(arg);
  }
  std::optional<std::uint64_t> office_seed;
  bool footprint = false;
  if (!positional.empty() && positional[0] == "--office" && positional.size() == 2)
    office_seed = std::stoull(positional[1]);
  if (!positional.empty() && positional[0] == "--footprint" && positional.size() == 2) {
    footprint = true;
    positional.erase(positional.begin());
  }
  if (office_seed || footprint) {
    mesh::GroundTruth gt;
    std::optional<eval::ObservedMesh> office_mesh;
    if (office_seed) {
      mesh::OfficeConfig office;
      office.area_m2 = 300.0;
      office.seed = *office_seed;
      const mesh::Scene scene = mesh::generateOffice(office);
      gt = scene.ground_truth;
      office_mesh = sceneMesh(scene);
    } else {
      gt = mesh::readGroundTruth(positional[0]);
    }
    auto fixture = rooms::test::placesFromFootprint(gt.footprint, gt.robot.radius_m, 0.2, 1.0);
    if (const char* out = std::getenv("DSGX_FIXTURE_OUT")) {
      dsg::writeDsg(fixture.graph, out);
      mesh::writeGroundTruth(gt, std::string(out) + ".gt.json");
    }
    if (office_mesh && use_probe) liftPlacesToTheirClearance(fixture.graph);
    return score(fixture.graph, gt, std::nullopt, overrides, verbose, use_probe,
                 office_mesh ? &*office_mesh : nullptr);
  }
  if (positional.size() < 2 || positional.size() > 3) {
    std::fprintf(stderr, "usage: %s GT.json DSG.json [MESH.ply] [--set key=value ...] [--verbose]\n",
                 argv[0]);
    return 2;
  }
  const mesh::GroundTruth gt = mesh::readGroundTruth(positional[0]);
  dsg::SceneGraph graph = dsg::readDsg(positional[1]);
  std::optional<eval::ObservedMesh> observed_mesh;
  if (positional.size() == 3)
    observed_mesh = eval::readPlyMesh(positional[2]);
  else
    observed_mesh = eval::observedMeshFromDsg(graph);
  return score(graph, gt, observed_mesh, overrides, verbose, use_probe);
}

int score(dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
          const std::optional<eval::ObservedMesh>& observed_mesh, const nlohmann::json& overrides,
          bool verbose, bool use_probe, const eval::ObservedMesh* probe_mesh) {
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kBuildingLayer)) graph.removeNode(id);
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kRoomLayer)) graph.removeNode(id);

  rooms::RoomsConfig cfg;
  config::loadConfig(cfg, overrides, "rooms");
  rooms::RoomFinder finder(cfg);
  std::optional<rooms::MeshPassageProbe> probe;
  if (!probe_mesh && observed_mesh) probe_mesh = &*observed_mesh;
  if (use_probe && probe_mesh && !probe_mesh->empty()) {
    const double floor = rooms::PlaceGraph::fromSceneGraph(graph).floorHeight();
    probe.emplace(probe_mesh->vertices, probe_mesh->faces, 0.05,
                  floor + std::min(cfg.door_probe_min_height_m, cfg.max_door_height_m),
                  floor + std::max(cfg.door_probe_max_height_m, cfg.max_door_height_m));
  }
  const rooms::RoomUpdateStats stats = finder.update(graph, probe ? &*probe : nullptr);

  const eval::EvalConfig eval_cfg;
  const eval::ObservedFloor floor =
      observed_mesh ? eval::observeFloor(*observed_mesh, gt, eval_cfg) : eval::ObservedFloor{};
  const eval::RoomMetrics m = eval::evaluateRooms(graph, gt, floor, eval_cfg);
  std::printf("places %zu, rooms %zu / matched %zu / GT %zu: precision %.2f, coverage %.2f, "
              "recall %.2f, unassigned %zu, level %.2f m\n",
              graph.numNodes(dsg::layout::kPlaceLayer), m.count, m.matched, m.gt_count,
              m.precision, m.coverage, m.recall, stats.unassigned_places,
              stats.threshold_m.value_or(-1.0));
  if (verbose) {
    if (const auto& seg = finder.lastSegmentation()) {
      std::printf("  sweep (threshold m: components):");
      for (const auto& step : seg->sweep) std::printf(" %.2f:%zu", step.threshold_m, step.num_components);
      std::printf("\n");
    }
    printRooms(graph, gt);
    auto printEdge = [&](const char* what, dsg::NodeId a, dsg::NodeId b) {
      const Eigen::Vector3d& x = graph.getNode(a).attributes().position;
      const Eigen::Vector3d& y = graph.getNode(b).attributes().position;
      std::printf("  %s: (%.2f, %.2f, %.2f) - (%.2f, %.2f, %.2f)\n", what, x.x(), x.y(), x.z(),
                  y.x(), y.y(), y.z());
    };
    if (const auto& seg = finder.lastSegmentation()) {
      for (const auto& [a, b] : seg->doorways) printEdge("doorway", a, b);
      for (const auto& [a, b] : seg->open_passages) printEdge("open passage (no doorway)", a, b);
      for (const auto& [a, b] : seg->confirmed_doorways) printEdge("  (seen doorway, low)", a, b);
      for (const auto& [a, b] : seg->unconfirmed_passages)
        printEdge("unconfirmed (low, no cut)", a, b);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
