// A development tool for the places layer: map a scene's ground-truth tour once through the
// front end (the sensor, noise and front-end defaults of `dsgx map --tour`), keep the TSDF,
// then re-extract the places from it as often as wanted with other PlacesConfig values and
// score them with the eval module's places metrics — the tour is the slow part, the places
// are not.
//
//   places_replay record SCENE FILE.tsdf        map the tour, write the TSDF (binary)
//   places_replay eval SCENE FILE.tsdf [k=v...] recompute ESDF + GVD, extractAll, metrics
//   places_replay probe FILE.tsdf X Y           the ESDF / TSDF column at (X, Y)
//
// `eval` prints the places metrics, the places outside the scene (no counted GT room, not on
// the footprint) and the components; keys are PlacesConfig fields (`min_distance_m=0.35`),
// plus `footprint_radius_m` (the tour's robot footprint given to the extractor; 0 = none).
// The ESDF is recomputed in one batch, so figures can differ slightly from the incremental
// ESDF of a real run; `dsgx map --tour` is the reference.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/front_end.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/render/camera.h"
#include "dsgx/render/sensor.h"

namespace dsgx::places {
namespace {

constexpr char kMagic[8] = {'d', 's', 'g', 'x', 't', 's', 'd', '1'};

render::SensorConfig tourSensor() {  // the app's exploration sensor (app/config_document.cc)
  render::SensorConfig c;
  c.noise.depth_noise_coeff_per_m = 0.0025;
  c.noise.dropout_probability = 0.005;
  c.noise.label_confusion_probability = 0.10;
  return c;
}

template <typename T>
void put(std::ofstream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
void get(std::ifstream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof v);
}

int record(const std::string& scene_name, const std::string& path) {
  const mesh::Scene scene = mesh::loadScene(scene_name, mesh::ImportConfig{});
  const mesh::GroundTruth& gt = scene.ground_truth;
  const auto tour = mesh::groundTruthTour(gt, mesh::TourConfig{});
  const double floor_z = gt.start ? gt.start->position.z() : 0.0;
  const render::Sensor sensor(scene, tourSensor());
  FrontEndConfig fc;
  fc.mesh_every_n_frames = 1000;  // the mesh is not needed
  fc.esdf_every_n_frames = 1000;  // nor the incremental ESDF: eval recomputes it
  FrontEnd fe(fc);
  for (std::size_t i = 0; i < tour.size(); ++i) {
    const Eigen::Vector3d eye(tour[i].xy.x(), tour[i].xy.y(), floor_z + 1.0);
    fe.processFrame(sensor.render(render::sensorPose(eye, tour[i].yaw_rad, 0.2), i));
    if (i % 200 == 0) std::fprintf(stderr, "frame %zu / %zu\n", i, tour.size());
  }
  const Layer<TsdfVoxel>& tsdf = fe.map().tsdf();
  std::ofstream out(path, std::ios::binary);
  out.write(kMagic, sizeof kMagic);
  put(out, tsdf.geometry().voxel_size_m);
  put(out, tsdf.geometry().voxels_per_side);
  const auto blocks = tsdf.sortedBlockIndices();
  put(out, static_cast<std::uint64_t>(blocks.size()));
  for (const BlockIndex& b : blocks) {
    put(out, b.x), put(out, b.y), put(out, b.z);
    for (const TsdfVoxel& v : tsdf.findBlock(b)->voxels()) put(out, v.distance_m), put(out, v.weight);
  }
  std::printf("%s: %zu frames, %zu TSDF blocks -> %s\n", scene_name.c_str(), tour.size(),
              blocks.size(), path.c_str());
  return out ? 0 : 1;
}

Layer<TsdfVoxel> readTsdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) throw std::runtime_error(path + ": not a TSDF dump");
  GridGeometry geo;
  get(in, geo.voxel_size_m);
  get(in, geo.voxels_per_side);
  Layer<TsdfVoxel> tsdf(geo);
  std::uint64_t n = 0;
  get(in, n);
  for (std::uint64_t i = 0; i < n; ++i) {
    BlockIndex b;
    get(in, b.x), get(in, b.y), get(in, b.z);
    Block<TsdfVoxel>& block = tsdf.allocateBlock(b);
    for (TsdfVoxel& v : block.voxels()) get(in, v.distance_m), get(in, v.weight);
  }
  if (!in) throw std::runtime_error(path + ": truncated");
  return tsdf;
}

int evaluate(const std::string& scene_name, const std::string& path, int argc, char** argv) {
  const mesh::Scene scene = mesh::loadScene(scene_name, mesh::ImportConfig{});
  const mesh::GroundTruth& gt = scene.ground_truth;
  nlohmann::json doc = config::dumpConfig(PlacesConfig{});
  double footprint_radius_m = 0.2;  // dsg.footprint.radius_m's default
  for (int i = 0; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::runtime_error("expected key=value: " + kv);
    if (kv.substr(0, eq) == "footprint_radius_m")
      footprint_radius_m = std::stod(kv.substr(eq + 1));
    else
      doc[kv.substr(0, eq)] = nlohmann::json::parse(kv.substr(eq + 1));
  }
  PlacesConfig pc;
  config::loadConfig(pc, doc, "places");
  const Layer<TsdfVoxel> tsdf = readTsdf(path);
  EsdfIntegrator esdf(tsdf.geometry(), EsdfConfig{});
  esdf.recompute(tsdf);
  dsg::SceneGraph graph;
  PlaceExtractor ex(pc);
  // The tour's footprint, as DsgBuilder feeds it during `dsgx map --tour`.
  if (footprint_radius_m > 0.0) {
    const double floor_z = gt.start ? gt.start->position.z() : 0.0;
    for (const auto& p : mesh::groundTruthTour(gt, mesh::TourConfig{}))
      ex.addFootprint({p.xy.x(), p.xy.y(), floor_z}, footprint_radius_m);
  }
  const PlaceUpdateStats s = ex.extractAll(esdf, graph);
  const eval::PlaceMetrics m = eval::evaluatePlaces(graph, gt, eval::EvalConfig{});
  std::printf("%s: %zu GVD voxels, %zu clusters, %zu filtered, %zu places, %zu gvd edges, %zu line "
              "edges (%.2f s)\n", scene_name.c_str(), esdf.gvd().size(), s.clusters, s.filtered,
              s.places, s.gvd_edges, s.line_edges, s.elapsed_s);
  std::printf("places %zu edges %zu components %zu disconnected %.3f outside %.3f paths %.3f "
              "(%zu pairs) mean path %.2f m\n", m.count, m.edges, m.components,
              m.disconnected_fraction, m.outside_fraction, m.paths_found, m.path_pairs,
              m.mean_shortest_path_m);
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto* a = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (gt.roomAt(a->position) || gt.footprint.navigable(a->position.head<2>())) continue;
    std::printf("  outside %s at (%.2f %.2f %.2f) r %.2f basis %u\n", dsg::symbolName(id).c_str(),
                a->position.x(), a->position.y(), a->position.z(), a->distance, a->num_basis_points);
  }
  // Components by size, with a representative position.
  std::map<dsg::NodeId, int> label;
  std::vector<std::pair<std::size_t, dsg::NodeId>> sizes;
  for (const dsg::NodeId start : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    if (label.count(start)) continue;
    std::vector<dsg::NodeId> stack{start};
    label[start] = 1;
    std::size_t size = 0;
    while (!stack.empty()) {
      const dsg::NodeId n = stack.back();
      stack.pop_back();
      ++size;
      for (const dsg::NodeId k : graph.neighbours(n))
        if (dsg::layout::isPlace(k) && !label.count(k)) label[k] = 1, stack.push_back(k);
    }
    sizes.emplace_back(size, start);
  }
  std::sort(sizes.rbegin(), sizes.rend());
  for (const auto& [size, id] : sizes) {
    const auto* a = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    const mesh::GtRoom* room = gt.roomAt(a->position);
    std::printf("  component %zu places from %s (%.2f %.2f %.2f) room %d\n", size,
                dsg::symbolName(id).c_str(), a->position.x(), a->position.y(), a->position.z(),
                room ? room->id : -1);
  }
  return 0;
}

// The ESDF column at (x, y) and the GVD voxels within 0.3 m of it.
int probe(const std::string& path, double x, double y) {
  const Layer<TsdfVoxel> tsdf = readTsdf(path);
  EsdfIntegrator esdf(tsdf.geometry(), EsdfConfig{});
  esdf.recompute(tsdf);
  const GridGeometry& geo = esdf.geometry();
  for (double z = 2.6; z >= -0.45; z -= geo.voxel_size_m) {
    const GlobalIndex g = geo.globalIndexOf({x, y, z});
    const EsdfVoxel* v = esdf.layer().findVoxel(g);
    const TsdfVoxel* t = tsdf.findVoxel(g);
    std::printf("z %5.2f: %s d %6.3f gvd %d basis %d tsdf %6.3f w %5.1f\n", z,
                !v || !v->observed ? "unknown" : v->fixed ? "site   " : v->inside ? "inside " : "free   ",
                v ? v->distance_m : 0.0f, v ? v->is_gvd : 0, v ? v->num_basis_points : 0,
                t ? t->distance_m : 0.0f, t ? t->weight : 0.0f);
  }
  return 0;
}

}  // namespace
}  // namespace dsgx::places

int main(int argc, char** argv) {
  try {
    if (argc >= 4 && std::string(argv[1]) == "record") return dsgx::places::record(argv[2], argv[3]);
    if (argc >= 5 && std::string(argv[1]) == "probe")
      return dsgx::places::probe(argv[2], std::stod(argv[3]), std::stod(argv[4]));
    if (argc >= 4 && std::string(argv[1]) == "eval")
      return dsgx::places::evaluate(argv[2], argv[3], argc - 4, argv + 4);
  } catch (const std::exception& e) {
    std::cerr << "places_replay: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "usage: places_replay record SCENE FILE.tsdf | eval SCENE FILE.tsdf [key=value...]\n";
  return 2;
}
