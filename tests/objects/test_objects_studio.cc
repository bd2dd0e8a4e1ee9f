// Objects of the bundled studio through the real Embree sensor along a subsampled ground-truth
// tour, incrementally per frame, against the scene's ground-truth objects: one-to-one matching
// on the same class with centroids <= 0.5 m apart (nearest pairs first).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <tuple>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/objects/object_extractor.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/sensor.h"

namespace dsgx::objects {
namespace {

constexpr int kTourStride = 2;        // every 2nd pose of the 5 Hz tour
constexpr double kMatchM = 0.5;       // centroid distance of a match
constexpr double kCameraHeightM = 1.0;  // the app's agent defaults
constexpr double kPitchRad = 0.2;

struct Match {
  double distance;
  std::size_t gt;
  dsg::NodeId node;
};

TEST(ObjectsStudio, PrecisionCoverageAndCentroidErrorAgainstGroundTruth) {
  const mesh::Scene scene = mesh::loadScene("studio", {});
  const mesh::GroundTruth& gt = scene.ground_truth;
  const auto tour = mesh::groundTruthTour(gt, mesh::TourConfig{});
  const render::Sensor sensor(scene, render::SensorConfig{});
  places::VoxelMap map;
  dsg::SceneGraph graph;
  ObjectExtractor extractor;
  const double floor_z = gt.start ? gt.start->position.z() : 0.0;
  std::set<int> observed_rooms;
  double update_s = 0.0, integrate_s = 0.0;
  std::size_t frames = 0;
  for (std::size_t i = 0; i < tour.size(); i += kTourStride, ++frames) {
    const auto& p = tour[i];
    const Eigen::Vector3d eye(p.xy.x(), p.xy.y(), floor_z + kCameraHeightM);
    const auto T = render::sensorPose(eye, p.yaw_rad, kPitchRad);
    const render::Frame frame = sensor.render(T, i);
    auto t0 = std::chrono::steady_clock::now();
    map.integrate(frame);
    auto t1 = std::chrono::steady_clock::now();
    extractor.update(map, graph, eye);
    auto t2 = std::chrono::steady_clock::now();
    integrate_s += std::chrono::duration<double>(t1 - t0).count();
    update_s += std::chrono::duration<double>(t2 - t1).count();
    if (const mesh::GtRoom* room = gt.roomAt({eye.x(), eye.y(), floor_z + 0.1})) observed_rooms.insert(room->id);
  }

  std::vector<dsg::NodeId> nodes;
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kObjectLayer))
    if (dsg::layout::isObject(id)) nodes.push_back(id);
  std::vector<Match> pairs;
  for (std::size_t g = 0; g < gt.objects.size(); ++g)
    for (dsg::NodeId id : nodes) {
      const auto& a = *graph.getNode(id).as<dsg::ObjectNodeAttributes>();
      const double d = (a.position - gt.objects[g].centroid).norm();
      if (a.name == gt.objects[g].class_name && d <= kMatchM) pairs.push_back({d, g, id});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Match& a, const Match& b) {
    return std::tie(a.distance, a.gt, a.node) < std::tie(b.distance, b.gt, b.node);
  });
  std::set<std::size_t> gt_done;
  std::set<dsg::NodeId> node_done;
  double error_sum = 0.0;
  std::size_t observed_gt = 0, observed_matched = 0;
  for (const Match& m : pairs) {
    if (gt_done.count(m.gt) || node_done.count(m.node)) continue;
    gt_done.insert(m.gt);
    node_done.insert(m.node);
    error_sum += m.distance;
  }
  for (std::size_t g = 0; g < gt.objects.size(); ++g)
    if (observed_rooms.count(gt.objects[g].room)) {
      ++observed_gt;
      observed_matched += gt_done.count(g);
    }
  for (dsg::NodeId id : nodes)
    if (!node_done.count(id)) {
      const auto& a = *graph.getNode(id).as<dsg::ObjectNodeAttributes>();
      std::printf("  unmatched node %s %s at (%.2f %.2f %.2f), %d voxels\n", dsg::symbolName(id).c_str(),
                  a.name.c_str(), a.position.x(), a.position.y(), a.position.z(),
                  a.metadata.at(dsg::layout::keys::kNumPoints).get<int>());
    }
  for (std::size_t g = 0; g < gt.objects.size(); ++g)
    if (!gt_done.count(g))
      std::printf("  missed GT %s '%s' room %d at (%.2f %.2f %.2f)\n", gt.objects[g].class_name.c_str(),
                  gt.objects[g].name.c_str(), gt.objects[g].room, gt.objects[g].centroid.x(),
                  gt.objects[g].centroid.y(), gt.objects[g].centroid.z());
  const double matched = static_cast<double>(node_done.size());
  const double precision = nodes.empty() ? 0.0 : matched / static_cast<double>(nodes.size());
  const double coverage_observed =
      observed_gt ? static_cast<double>(observed_matched) / static_cast<double>(observed_gt) : 0.0;
  const double coverage_all = matched / static_cast<double>(gt.objects.size());
  const double mean_error = matched > 0 ? error_sum / matched : 0.0;
  std::printf(
      "studio: %zu frames, %zu object nodes, %zu matched; precision %.3f, coverage %.3f of %zu GT "
      "objects in observed rooms (%.3f of all %zu), mean centroid error %.3f m; object update "
      "%.2f ms/frame beside integration %.2f ms/frame\n",
      frames, nodes.size(), node_done.size(), precision, coverage_observed, observed_gt,
      coverage_all, gt.objects.size(), mean_error, 1e3 * update_s / static_cast<double>(frames),
      1e3 * integrate_s / static_cast<double>(frames));
  EXPECT_GE(precision, 0.90);
  EXPECT_LE(mean_error, 0.15);
  EXPECT_GE(coverage_observed, 0.5);
}

}  // namespace
}  // namespace dsgx::objects
