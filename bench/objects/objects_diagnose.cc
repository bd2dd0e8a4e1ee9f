// Object-layer diagnostic on a bundled scene: maps the exhaustive ground-truth tour with the
// exploration sensor (the `dsgx map --tour` defaults: camera 1.0 m high pitched 0.2 rad down,
// 0.0025 z² depth noise, 0.5 % dropout, 10 % per-object label confusion), extracts the objects
// in one batch (ObjectExtractor::updateAll, what the session's finish does) and scores them as
// eval/ does (same class, centroids ≤ 0.5 m, optimal one-to-one). Then it explains the errors:
//   every false positive: the nearest GT object of its class (matched to another node:
//     "duplicate"; unmatched but too far: "offset"), else the GT object of another class whose
//     box holds its centre ("wrong class"), else "no GT object";
//   every missed GT object: pixels of its instance the tour saw within the integration range,
//     the object-surface voxels in its box by MAP class, and the nearest node of its class.
//
// Usage: objects_diagnose SCENE [--seed N] [--max-frames N] [--set objects.key=value ...]
//        [--tour.key=value via --set tour.key=value] [--quiet]
//        [--map-cache FILE]  reads the tour's map from FILE, or maps and writes it there
//        [--variant objects.k=v,objects.k=v ...]  scores one more extraction per variant
//                            (the --set overrides plus the variant's) on the same map
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "dsgx/core/config.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/assignment.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/objects/floor_completion.h"
#include "dsgx/objects/object_extractor.h"
#include "dsgx/objects/surface_voxels.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/sensor.h"
#include "dsgx/render/tour_visibility.h"

namespace dsgx::objects {
namespace {

struct Options {
  std::string scene;
  std::uint64_t seed = 0;
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();
  std::vector<std::string> sets;
  std::vector<std::string> variants;  // each "k=v,k=v": one more extraction of the same map
  std::string map_cache;              // file holding the tour's map (written when missing)
  std::string list_class;             // lists every node and GT object of this class
  bool quiet = false;
};

struct Found {
  dsg::NodeId id;
  std::string cls;
  Eigen::Vector3d centre;
  std::size_t points;
  Eigen::Vector3d size;
  Eigen::AlignedBox3d aabb;
};

// Distance between two boxes (0 when they touch or overlap) [m].
double boxGap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0).norm();
}

bool insideBox(const mesh::OrientedBox& b, const Eigen::Vector3d& p, double margin_m) {
  const Eigen::Vector3d local = b.rotation.transpose() * (p - b.center);
  return (local.cwiseAbs() - b.half_extents_m).maxCoeff() <= margin_m;
}

// The tour's map and seen pixels, cached in a file so that extraction variants (another
// config, another build of the extractor) can be compared on one map: mapping the office tour
// takes minutes. Raw voxel bytes: the file is only read by the binary that wrote it.
template <typename V>
void writeLayer(std::FILE* f, const places::Layer<V>& layer) {
  const auto blocks = layer.sortedBlockIndices();
  const std::uint64_t n = blocks.size();
  std::fwrite(&n, sizeof n, 1, f);
  for (const auto& b : blocks) {
    const places::Block<V>& block = *layer.findBlock(b);
    const int xyz[3] = {b.x, b.y, b.z};
    std::fwrite(xyz, sizeof xyz, 1, f);
    std::fwrite(&block.generation, sizeof block.generation, 1, f);
    std::fwrite(block.voxels().data(), sizeof(V), block.voxels().size(), f);
  }
}

template <typename V>
bool readLayer(std::FILE* f, places::Layer<V>& layer) {
  std::uint64_t n = 0;
  if (std::fread(&n, sizeof n, 1, f) != 1) return false;
  for (std::uint64_t i = 0; i < n; ++i) {
    int xyz[3];
    std::uint64_t generation = 0;
    if (std::fread(xyz, sizeof xyz, 1, f) != 1 || std::fread(&generation, sizeof generation, 1, f) != 1)
      return false;
    places::Block<V>& block = layer.allocateBlock(places::BlockIndex(xyz[0], xyz[1], xyz[2]));
    block.generation = generation;
    block.updated = true;
    if (std::fread(block.voxels().data(), sizeof(V), block.voxels().size(), f) != block.voxels().size())
      return false;
  }
  return true;
}

void writeCache(const std::string& path, const places::VoxelMap& map, std::size_t frames,
                const std::map<std::uint32_t, std::size_t>& seen) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return;
  const std::uint64_t header[2] = {frames, seen.size()};
  std::fwrite(header, sizeof header, 1, f);
  for (const auto& [instance, px] : seen) {
    const std::uint64_t kv[2] = {instance, px};
    std::fwrite(kv, sizeof kv, 1, f);
  }
  writeLayer(f, map.tsdf());
  writeLayer(f, map.occupancy());
  writeLayer(f, map.semantics());
  std::fclose(f);
  std::rename(tmp.c_str(), path.c_str());
}

bool readCache(const std::string& path, places::VoxelMap& map, std::size_t& frames,
               std::map<std::uint32_t, std::size_t>& seen) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::uint64_t header[2];
  bool ok = std::fread(header, sizeof header, 1, f) == 1;
  for (std::uint64_t i = 0; ok && i < header[1]; ++i) {
    std::uint64_t kv[2];
    ok = std::fread(kv, sizeof kv, 1, f) == 1;
    if (ok) seen[static_cast<std::uint32_t>(kv[0])] = kv[1];
  }
  ok = ok && readLayer(f, map.tsdf()) && readLayer(f, map.occupancy()) && readLayer(f, map.semantics());
  std::fclose(f);
  frames = header[0];
  return ok;
}

// What fills the space between two boxes (the box spanning their gap, within their common
// height): observed free / unknown / other voxels and the MAP classes of the labelled ones.
std::string gapContents(const places::VoxelMap& map, const Eigen::AlignedBox3d& a,
                        const Eigen::AlignedBox3d& b) {
  Eigen::AlignedBox3d gap;
  for (int d = 0; d < 3; ++d) {
    const double lo = std::max(a.min()[d], b.min()[d]), hi = std::min(a.max()[d], b.max()[d]);
    // Separated along d: the span between the faces; overlapping: the overlap.
    gap.min()[d] = lo <= hi ? lo : hi;
    gap.max()[d] = lo <= hi ? hi : lo;
  }
  const double v = map.geometry().voxel_size_m;
  std::size_t free = 0, unknown = 0, near_surface = 0;
  std::map<std::string, std::size_t> classes;
  for (double x = gap.min().x() + v / 2; x < gap.max().x(); x += v)
    for (double y = gap.min().y() + v / 2; y < gap.max().y(); y += v)
      for (double z = gap.min().z() + v / 2; z < gap.max().z(); z += v) {
        const Eigen::Vector3d p(x, y, z);
        const auto d = map.distanceAt(p);
        if (!d) ++unknown;
        else if (*d > 1.5 * v) ++free;
        else ++near_surface;
        const std::uint16_t c = map.classAt(p);
        if (c != places::SemanticVoxel::kNoClass) ++classes[std::string(mesh::className(mesh::ClassId{c}))];
      }
  std::string out = fmt::format(" | gap: free {} unknown {} surface {}", free, unknown, near_surface);
  for (const auto& [c, n] : classes) out += fmt::format(" {}:{}", c, n);
  return out;
}

ObjectsConfig objectsConfig(const std::vector<std::string>& sets) {
  nlohmann::json doc = {{"objects", config::dumpConfig(ObjectsConfig{})}};
  for (const auto& s : sets)
    if (s.rfind("objects.", 0) == 0) config::applyOverride(doc, s);
  ObjectsConfig ocfg;
  config::loadConfig(ocfg, doc["objects"], "objects");
  return ocfg;
}

int score(const Options& opt, const mesh::GroundTruth& gt, const places::VoxelMap& map,
          std::size_t frames, const std::map<std::uint32_t, std::size_t>& seen_pixels,
          const ObjectsConfig& ocfg, bool quiet);

// For the GT objects the tour never saw: the tour, its sensor and camera (set by run()).
struct TourView {
  const std::vector<mesh::TourPose>* tour = nullptr;
  const render::Sensor* sensor = nullptr;
  double eye_z_m = 0.0, pitch_rad = 0.0;
};
TourView g_view;

// Where a never-seen GT object is: its room, the nearest tour viewpoint, the elevation of its
// centre from there, and what a camera there pointed straight at it sees (pixels of the
// object, the class at the image centre and its depth against the object's distance).
std::string whereUnseen(const mesh::GroundTruth& gt, const mesh::GtObject& g) {
  if (!g_view.tour || g_view.tour->empty()) return {};
  std::string room = "no room";
  for (const auto& r : gt.rooms)
    if (r.id == g.room)
      room = fmt::format("room {} '{}' {}", r.id, r.label, r.counted ? "counted" : "uncounted (" + r.not_counted_reason + ")");
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  for (const auto& p : *g_view.tour)
    if ((p.xy - g.centroid.head<2>()).norm() < best) best = (p.xy - g.centroid.head<2>()).norm(), xy = p.xy;
  const Eigen::Vector3d eye(xy.x(), xy.y(), g_view.eye_z_m);
  const Eigen::Vector3d d = g.centroid - eye;
  const double yaw = std::atan2(d.y(), d.x()), elevation = std::atan2(d.z(), d.head<2>().norm());
  const render::Frame f = g_view.sensor->render(render::sensorPose(eye, yaw, -elevation), 0);
  std::size_t px = 0;
  for (std::size_t i = 0; i < f.pixelCount(); ++i) px += f.instance_id[i] == g.instance;
  const std::size_t c = (f.intrinsics.height / 2) * f.intrinsics.width + f.intrinsics.width / 2;
  return fmt::format(" | {}; nearest viewpoint {:.2f} m, elevation {:+.0f} deg (camera {:+.0f}..{:+.0f}); "
                     "aimed at it: {} px, centre hits {} at {:.2f} m (object {:.2f} m)",
                     room, best, elevation * 180 / M_PI, -g_view.pitch_rad * 180 / M_PI - 23.4,
                     -g_view.pitch_rad * 180 / M_PI + 23.4 + 0.5 * 180 / M_PI, px,
                     mesh::className(mesh::ClassId{f.class_id[c]}), f.depth_m[c], d.norm());
}

int run(const Options& opt) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const mesh::Scene scene = mesh::loadScene(opt.scene, mesh::ImportConfig{});
  const mesh::GroundTruth& gt = scene.ground_truth;

  // Configs: objects and tour sections, overridable with --set.
  nlohmann::json doc = {{"objects", config::dumpConfig(ObjectsConfig{})},
                        {"tour", config::dumpConfig(mesh::TourConfig{})},
                        {"agent", {{"camera_height_m", 1.0}, {"camera_pitch_rad", 0.2}}}};
  for (const auto& s : opt.sets) config::applyOverride(doc, s);
  ObjectsConfig ocfg;
  config::loadConfig(ocfg, doc["objects"], "objects");
  mesh::TourConfig tcfg;
  config::loadConfig(tcfg, doc["tour"], "tour");
  // The app's agent defaults (builder::AgentConfig).
  const double camera_height_m = doc["agent"]["camera_height_m"].get<double>();
  const double camera_pitch_rad = doc["agent"]["camera_pitch_rad"].get<double>();

  render::SensorConfig scfg;
  scfg.noise.depth_noise_coeff_per_m = 0.0025;
  scfg.noise.dropout_probability = 0.005;
  scfg.noise.label_confusion_probability = 0.10;
  scfg.noise.seed = opt.seed;
  const render::Sensor sensor(scene, scfg);
  const auto tour = render::sceneTour(scene, tcfg, scfg.camera, camera_height_m, camera_pitch_rad);
  const double floor_z = gt.start->position.z();
  places::VoxelMap map;
  const double max_range = map.config().max_integration_range_m;
  std::map<std::uint32_t, std::size_t> seen_pixels;
  std::size_t frames = std::min(tour.size(), opt.max_frames);
  if (opt.map_cache.empty() || !readCache(opt.map_cache, map, frames, seen_pixels)) {
    map = places::VoxelMap{};
    seen_pixels.clear();
    frames = std::min(tour.size(), opt.max_frames);
    for (std::size_t i = 0; i < frames; ++i) {
      const Eigen::Vector3d eye(tour[i].xy.x(), tour[i].xy.y(), floor_z + camera_height_m);
      const render::Frame f = sensor.render(
          render::sensorPose(eye, tour[i].yaw_rad, camera_pitch_rad - tour[i].tilt_up_rad), i);
      for (std::size_t p = 0; p < f.pixelCount(); ++p)
        if (f.instance_id[p] != 0 && f.depth_m[p] > 0 && f.depth_m[p] <= max_range)
          ++seen_pixels[f.instance_id[p]];
      map.integrate(f);
    }
    if (!opt.map_cache.empty()) writeCache(opt.map_cache, map, frames, seen_pixels);
  }
  g_view = {&tour, &sensor, floor_z + camera_height_m, camera_pitch_rad};
  int rc = score(opt, gt, map, frames, seen_pixels, ocfg, opt.quiet);
  for (const std::string& v : opt.variants) {
    std::vector<std::string> sets = opt.sets;
    for (std::size_t b = 0, e; b < v.size(); b = e + 1) {
      e = v.find(',', b);
      if (e == std::string::npos) e = v.size();
      sets.push_back(v.substr(b, e - b));
    }
    fmt::print("== variant {}\n", v);
    rc = std::max(rc, score(opt, gt, map, frames, seen_pixels, objectsConfig(sets), true));
  }
  return rc;
}

int score(const Options& opt, const mesh::GroundTruth& gt, const places::VoxelMap& map,
          std::size_t frames, const std::map<std::uint32_t, std::size_t>& seen_pixels,
          const ObjectsConfig& ocfg, bool quiet) {
  dsg::SceneGraph graph;
  ObjectExtractor extractor(ocfg);
  extractor.updateAll(map, graph);
  std::vector<Found> found;
  for (const auto& [id, o] : extractor.objects()) {
    const dsg::Node* node = graph.findNode(id);
    const auto* a = node ? node->as<dsg::ObjectNodeAttributes>() : nullptr;
    if (!a) continue;
    found.push_back({id, a->name, a->bounding_box.center, o.summary.num_points, o.summary.aabb.sizes(),
                     o.summary.aabb});
  }

  // Matching as eval/ does it.
  const double kMatch = 0.5;
  std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> by_class;
  for (std::size_t i = 0; i < found.size(); ++i) by_class[found[i].cls].first.push_back(i);
  for (std::size_t j = 0; j < gt.objects.size(); ++j) by_class[gt.objects[j].class_name].second.push_back(j);
  std::vector<long> match_of_found(found.size(), -1), match_of_gt(gt.objects.size(), -1);
  double total = 0;
  std::size_t matched = 0;
  for (const auto& [name, sides] : by_class) {
    const auto& [l, r] = sides;
    if (l.empty() || r.empty()) continue;
    eval::CostMatrix cost(l.size(), std::vector<std::optional<double>>(r.size()));
    for (std::size_t a = 0; a < l.size(); ++a)
      for (std::size_t b = 0; b < r.size(); ++b) {
        const double d = (found[l[a]].centre - gt.objects[r[b]].centroid).norm();
        if (d <= kMatch) cost[a][b] = d;
      }
    for (const auto& [a, b] : eval::optimalAssignment(cost)) {
      match_of_found[l[a]] = static_cast<long>(r[b]);
      match_of_gt[r[b]] = static_cast<long>(l[a]);
      total += *cost[a][b];
      ++matched;
    }
  }
  fmt::print("{}: {} frames, {} objects, {} GT, {} matched: precision {:.3f} coverage {:.3f} "
             "mean error {:.4f} m\n",
             opt.scene, frames, found.size(), gt.objects.size(), matched,
             found.empty() ? 0.0 : double(matched) / found.size(),
             double(matched) / gt.objects.size(), matched ? total / matched : 0.0);
  if (quiet) return 0;

  // Matched errors, worst first.
  std::vector<std::pair<double, std::size_t>> errs;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (match_of_found[i] >= 0)
      errs.push_back({(found[i].centre - gt.objects[match_of_found[i]].centroid).norm(), i});
  std::sort(errs.rbegin(), errs.rend());
  fmt::print("-- matched, largest errors\n");
  for (std::size_t k = 0; k < std::min<std::size_t>(errs.size(), 12); ++k) {
    const Found& f = found[errs[k].second];
    const auto& g = gt.objects[match_of_found[errs[k].second]];
    const Eigen::Vector3d d = f.centre - g.centroid;
    fmt::print("  {:14s} {:5.3f} m  d=({:+.2f},{:+.2f},{:+.2f}) size ({:.2f},{:.2f},{:.2f}) vs GT "
               "({:.2f},{:.2f},{:.2f}) {}\n",
               f.cls, errs[k].first, d.x(), d.y(), d.z(), f.size.x(), f.size.y(), f.size.z(),
               2 * g.box.half_extents_m.x(), 2 * g.box.half_extents_m.y(),
               2 * g.box.half_extents_m.z(), g.name);
  }

  // Which faces of the node's box are off: per axis, the node box's min and max minus the GT
  // box's (world axis-aligned bounds of its oriented box); + beyond the GT box on the max side.
  fmt::print("-- matched with error > 0.15 m: face offsets (node - GT) min/max per axis\n");
  for (const auto& [err, i] : errs) {
    if (err <= 0.15) break;
    const Found& f = found[i];
    const auto& g = gt.objects[match_of_found[i]];
    const Eigen::Vector3d gh = g.box.rotation.cwiseAbs() * g.box.half_extents_m;
    const Eigen::Vector3d lo = f.aabb.min() - (g.centroid - gh), hi = f.aabb.max() - (g.centroid + gh);
    fmt::print("  {:14s} {:5.3f} m  x {:+.2f}/{:+.2f}  y {:+.2f}/{:+.2f}  z {:+.2f}/{:+.2f}  pts {} {}\n",
               f.cls, err, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), f.points, g.name);
  }

  fmt::print("-- matched, bottom > 0.2 m above the GT's: what lies under the box\n");
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (match_of_found[i] < 0) continue;
    const auto& g = gt.objects[match_of_found[i]];
    const double gt_bottom = g.centroid.z() - (g.box.rotation.cwiseAbs() * g.box.half_extents_m).z();
    if (found[i].aabb.min().z() - gt_bottom <= 0.2) continue;
    const auto& o = extractor.objects().at(found[i].id);
    FloorCompletion fc;
    fc.max_extension_m = 1.5;
    const FloorProbe p = probeFloor(o.summary.obb, map, fc);
    fmt::print("  {:14s} bottom +{:.2f} m: floor {} drop {:.2f} columns {} free {} surface {} {}\n",
               found[i].cls, found[i].aabb.min().z() - gt_bottom,
               p.floor_z_m ? fmt::format("{:.2f}", *p.floor_z_m) : std::string("none"), p.drop_m,
               p.columns, p.open_free, p.open_surface, g.name);
  }

  fmt::print("-- boxes completed to the floor: class, drop, error (GT name) or FP\n");
  for (std::size_t i = 0; i < found.size(); ++i) {
    const auto& o = extractor.objects().at(found[i].id);
    if (o.summary.floor_extension_m <= 0.0) continue;
    const Eigen::Vector3d seen = o.summary.obb.center;
    fmt::print("  {:14s} drop {:.2f} m at ({:.2f},{:.2f},{:.2f}) pts {}: {}\n", found[i].cls,
               o.summary.floor_extension_m, seen.x(), seen.y(), seen.z(), found[i].points,
               match_of_found[i] >= 0
                   ? fmt::format("error {:.3f} m (as seen {:.3f} m) {}",
                                 (found[i].centre - gt.objects[match_of_found[i]].centroid).norm(),
                                 (seen + o.summary.wall_extension / 2 - gt.objects[match_of_found[i]].centroid).norm(),
                                 gt.objects[match_of_found[i]].name)
                   : std::string("FP"));
  }

  if (!opt.list_class.empty()) {
    fmt::print("-- {} nodes and GT objects\n", opt.list_class);
    for (std::size_t i = 0; i < found.size(); ++i)
      if (found[i].cls == opt.list_class)
        fmt::print("  node {:4d} pts box ({:.2f},{:.2f},{:.2f})-({:.2f},{:.2f},{:.2f}) {}\n", found[i].points,
                   found[i].aabb.min().x(), found[i].aabb.min().y(), found[i].aabb.min().z(),
                   found[i].aabb.max().x(), found[i].aabb.max().y(), found[i].aabb.max().z(),
                   match_of_found[i] >= 0 ? "matched " + gt.objects[match_of_found[i]].name : "FP");
    for (std::size_t j = 0; j < gt.objects.size(); ++j)
      if (gt.objects[j].class_name == opt.list_class) {
        const auto& g = gt.objects[j];
        fmt::print("  GT '{}' at ({:.2f},{:.2f},{:.2f}) half ({:.2f},{:.2f},{:.2f}) yaw {:.0f} deg {}\n", g.name,
                   g.centroid.x(), g.centroid.y(), g.centroid.z(), g.box.half_extents_m.x(),
                   g.box.half_extents_m.y(), g.box.half_extents_m.z(),
                   std::atan2(g.box.rotation(1, 0), g.box.rotation(0, 0)) * 180 / 3.14159265,
                   match_of_gt[j] >= 0 ? "matched" : "missed");
      }
  }

  fmt::print("-- false positives\n");
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (match_of_found[i] >= 0) continue;
    const Found& f = found[i];
    std::string cause = "no GT object";
    double best = std::numeric_limits<double>::infinity();
    long near = -1;
    for (std::size_t j = 0; j < gt.objects.size(); ++j)
      if (gt.objects[j].class_name == f.cls) {
        const double d = (gt.objects[j].centroid - f.centre).norm();
        if (d < best) best = d, near = static_cast<long>(j);
      }
    if (near >= 0 && best <= kMatch)
      cause = fmt::format("duplicate of GT '{}' ({:.2f} m)", gt.objects[near].name, best);
    else if (near >= 0 && best <= 1.5)
      cause = fmt::format("offset from GT '{}' ({:.2f} m, {})", gt.objects[near].name, best,
                          match_of_gt[near] >= 0 ? "matched" : "unmatched");
    else
      for (const auto& g : gt.objects)
        if (insideBox(g.box, f.centre, 0.1)) {
          cause = fmt::format("wrong class: inside GT {} '{}'", g.class_name, g.name);
          break;
        }
    double gap = std::numeric_limits<double>::infinity();
    long other = -1;
    for (std::size_t k = 0; k < found.size(); ++k)
      if (k != i && found[k].cls == f.cls && boxGap(found[k].aabb, f.aabb) < gap)
        gap = boxGap(found[k].aabb, f.aabb), other = static_cast<long>(k);
    const std::string neighbour =
        other < 0 ? std::string("none")
                  : fmt::format("gap {:.2f} m to {} pts ({})", gap, found[other].points,
                                match_of_found[other] >= 0 ? "matched" : "unmatched");
    fmt::print("  {:14s} pts {:4d} size ({:.2f},{:.2f},{:.2f}) at ({:.2f},{:.2f},{:.2f}): {}; same class {}{}\n",
               f.cls, f.points, f.size.x(), f.size.y(), f.size.z(), f.centre.x(), f.centre.y(),
               f.centre.z(), cause, neighbour,
               other >= 0 && gap > 0 ? gapContents(map, f.aabb, found[other].aabb) : std::string());
  }

  fmt::print("-- same-class node pairs within 0.4 m (box gap)\n");
  for (std::size_t i = 0; i < found.size(); ++i)
    for (std::size_t k = i + 1; k < found.size(); ++k) {
      if (found[i].cls != found[k].cls) continue;
      const double gap = boxGap(found[i].aabb, found[k].aabb);
      if (gap > 0.4) continue;
      auto status = [&](std::size_t n) {
        return match_of_found[n] >= 0
                   ? fmt::format("{} pts matched {:.2f} m", found[n].points,
                                 (found[n].centre - gt.objects[match_of_found[n]].centroid).norm())
                   : fmt::format("{} pts FP", found[n].points);
      };
      Eigen::AlignedBox3d u = found[i].aabb;
      u.extend(found[k].aabb);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& g : gt.objects)
        if (g.class_name == found[i].cls) best = std::min(best, (g.centroid - u.center()).norm());
      fmt::print("  {:14s} gap {:.2f}: {} | {} | union centre to nearest GT {:.2f} m\n", found[i].cls, gap,
                 status(i), status(k), best);
    }

  fmt::print("-- missed GT objects\n");
  const SurfaceFilter filter(ocfg, map);
  std::vector<SurfaceVoxel> surface;
  for (const auto& b : map.semantics().sortedBlockIndices()) filter.collect(map, b, surface);
  for (std::size_t j = 0; j < gt.objects.size(); ++j) {
    if (match_of_gt[j] >= 0) continue;
    const auto& g = gt.objects[j];
    std::map<std::string, std::size_t> voxels;
    for (const SurfaceVoxel& s : surface)
      if (insideBox(g.box, map.geometry().centerOf(s.index), 0.05))
        ++voxels[std::string(mesh::className(mesh::ClassId{s.class_id}))];
    std::string vs;
    for (const auto& [c, n] : voxels) vs += fmt::format("{}:{} ", c, n);
    double best = std::numeric_limits<double>::infinity();
    long near = -1;
    for (std::size_t i = 0; i < found.size(); ++i)
      if (found[i].cls == g.class_name) {
        const double d = (found[i].centre - g.centroid).norm();
        if (d < best) best = d, near = static_cast<long>(i);
      }
    const auto px = seen_pixels.count(g.instance) ? seen_pixels.at(g.instance) : 0;
    const Eigen::Vector3d size = 2 * g.box.half_extents_m;
    fmt::print("  {:14s} '{}' at ({:.2f},{:.2f},{:.2f}) size ({:.2f},{:.2f},{:.2f}) px {} | voxels {}| "
               "nearest node {}\n",
               g.class_name, g.name, g.centroid.x(), g.centroid.y(), g.centroid.z(), size.x(),
               size.y(), size.z(), px, vs,
               near >= 0 ? fmt::format("{:.2f} m ({} pts, {})", best, found[near].points,
                                       match_of_found[near] >= 0 ? "matched" : "unmatched")
                         : std::string("none"));
    if (px == 0) fmt::print("    {}\n", whereUnseen(gt, g));
  }
  return 0;
}

}  // namespace
}  // namespace dsgx::objects

int main(int argc, char** argv) {
  dsgx::objects::Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) opt.seed = std::stoull(argv[++i]);
    else if (a == "--max-frames" && i + 1 < argc) opt.max_frames = std::stoull(argv[++i]);
    else if (a == "--set" && i + 1 < argc) opt.sets.push_back(argv[++i]);
    else if (a == "--variant" && i + 1 < argc) opt.variants.push_back(argv[++i]);
    else if (a == "--map-cache" && i + 1 < argc) opt.map_cache = argv[++i];
    else if (a == "--list" && i + 1 < argc) opt.list_class = argv[++i];
    else if (a == "--quiet") opt.quiet = true;
    else opt.scene = a;
  }
  if (opt.scene.empty()) {
    std::fprintf(stderr, "usage: objects_diagnose SCENE [--seed N] [--max-frames N] [--set k=v] [--variant k=v,k=v] [--map-cache FILE]\n");
    return 2;
  }
  try {
    return dsgx::objects::run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "objects_diagnose: %s\n", e.what());
    return 2;
  }
}
