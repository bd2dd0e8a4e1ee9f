// The tour's object viewpoints on an analytic scene: a room cut by a partition (a gap at its
// north end), a chair behind it that the room's viewpoint cannot see. Without object
// viewpoints the tour never passes the partition; with them it stops east of it, facing the
// chair, at the nearest cell from which rays reach the chair.
#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/render/tour_visibility.h"

namespace dsgx::render {
namespace {

void addBox(mesh::Scene& scene, const char* cls, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  auto& inst = scene.addInstance(mesh::classFromName(cls), cls);
  for (int i = 0; i < 8; ++i)
    inst.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) inst.triangles.emplace_back(t[0], t[1], t[2]);
}

constexpr double kPartitionX = 3.45;  // the partition spans x 3.4..3.5, y 0..3
const Eigen::Vector3d kChairLo(4.5, 1.0, 0.0), kChairHi(5.0, 1.5, 0.8);

// 6 x 4 m room, start (1, 1.5); the footprint keeps 0.25 m off the partition and the chair;
// `enclosed`: a cabinet 5 cm round the chair hides it from everywhere.
mesh::Scene partitionedRoom(bool enclosed = false) {
  mesh::Scene scene;
  addBox(scene, "floor", {0.0f, 0.0f, -0.1f}, {6.0f, 4.0f, 0.0f});
  addBox(scene, "wall", {3.4f, 0.0f, 0.0f}, {3.5f, 3.0f, 2.5f});
  if (enclosed)
    addBox(scene, "cabinet", (kChairLo - Eigen::Vector3d(0.05, 0.05, 0)).cast<float>(),
           (kChairHi + Eigen::Vector3d::Constant(0.05)).cast<float>());
  addBox(scene, "chair", kChairLo.cast<float>(), kChairHi.cast<float>());
  mesh::GroundTruth& gt = scene.ground_truth;
  gt.rooms.push_back({0, "room", "living_room", {{0, 0}, {6, 0}, {6, 4}, {0, 4}}, 0.0, 2.5, 24.0, true, ""});
  mesh::GtObject chair;
  chair.instance = scene.instances().back().id.value;
  chair.class_name = "chair";
  chair.centroid = (kChairLo + kChairHi) / 2;
  chair.box.center = chair.centroid;
  chair.box.half_extents_m = (kChairHi - kChairLo) / 2;
  chair.room = 0;
  gt.objects.push_back(chair);
  gt.start = mesh::StartPose{{1.0, 1.5, 0.0}, 0.0};
  auto& fp = gt.footprint;
  fp.resolution_m = 0.05;
  fp.width = 120;
  fp.height = 80;
  fp.cells.assign(static_cast<std::size_t>(fp.width) * fp.height, 0);
  for (int y = 0; y < fp.height; ++y)
    for (int x = 0; x < fp.width; ++x) {
      const Eigen::Vector2d p((x + 0.5) * 0.05, (y + 0.5) * 0.05);
      const bool partition = p.x() > 3.15 && p.x() < 3.75 && p.y() < 3.25;
      const bool at_chair = p.x() > 4.25 && p.x() < 5.25 && p.y() > 0.75 && p.y() < 1.75;
      const bool at_wall = p.x() < 0.25 || p.y() < 0.25 || p.x() > 5.75 || p.y() > 3.75;
      fp.cells[static_cast<std::size_t>(y) * fp.width + x] = !(partition || at_chair || at_wall);
    }
  return scene;
}

bool eastOfPartition(const mesh::TourPose& p) { return p.xy.x() > kPartitionX; }

bool samePoses(const std::vector<mesh::TourPose>& a, const std::vector<mesh::TourPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].t_s != b[i].t_s || a[i].xy != b[i].xy || a[i].yaw_rad != b[i].yaw_rad ||
        a[i].tilt_up_rad != b[i].tilt_up_rad)
      return false;
  return true;
}

TEST(TourVisibility, RaysReachTheChairOnlyPastThePartition) {
  const mesh::Scene scene = partitionedRoom();
  const RaycastScene raycast(scene);
  const auto visible = tourVisibility(raycast, scene, TourCamera{});
  const mesh::GtObject& chair = scene.ground_truth.objects.front();
  EXPECT_TRUE(visible({4.0, 2.5}, chair));
  EXPECT_TRUE(visible({5.5, 3.0}, chair));
  EXPECT_FALSE(visible({3.0, 2.0}, chair));  // behind the partition
  EXPECT_FALSE(visible({1.0, 1.5}, chair));
  // Beyond the range, or outside the vertical field of view (a camera that does not look up,
  // pitched 1 rad up, sees nothing of a chair below the eye).
  TourCamera near_only;
  near_only.range_m = 0.5;
  EXPECT_FALSE(tourVisibility(raycast, scene, near_only)({4.0, 2.5}, chair));
  TourCamera up;
  up.pitch_rad = -1.0;
  up.look_up_rad = 0.0;
  EXPECT_FALSE(tourVisibility(raycast, scene, up)({4.0, 2.5}, chair));
}

TEST(TourVisibility, TourStopsToFaceAnObjectNoRoomViewpointSees) {
  const mesh::Scene scene = partitionedRoom();
  const CameraConfig camera;
  mesh::TourConfig cfg;
  cfg.object_viewpoints = false;
  const auto rooms_only = sceneTour(scene, cfg, camera, 1.0, 0.2);
  for (const auto& p : rooms_only) EXPECT_FALSE(eastOfPartition(p));

  cfg.object_viewpoints = true;
  const auto tour = sceneTour(scene, cfg, camera, 1.0, 0.2);
  ASSERT_GT(tour.size(), rooms_only.size());
  EXPECT_TRUE(samePoses(tour, sceneTour(scene, cfg, camera, 1.0, 0.2))) << "deterministic";
  // The tour's last stop: east of the partition, at least object_view_min_m from the chair,
  // sweeping object_look_rad centred on it, level and then tilted up.
  const Eigen::Vector2d chair = ((kChairLo + kChairHi) / 2).head<2>();
  const Eigen::Vector2d stop = tour.back().xy;
  EXPECT_TRUE(eastOfPartition(tour.back()));
  const double d = (stop - chair).norm();
  EXPECT_GE(d, cfg.object_view_min_m);
  EXPECT_LE(d, cfg.object_view_min_m + 0.15);  // the nearest visible cell (0.1 m grid)
  const double to_chair = std::atan2(chair.y() - stop.y(), chair.x() - stop.x());
  const auto n = static_cast<std::size_t>(
      std::ceil(cfg.object_look_rad / (cfg.turn_rate_rad_s / cfg.frame_rate_hz) - 1e-9));
  ASSERT_GT(tour.size(), 2 * n);
  const auto offset = [&](const mesh::TourPose& p) { return std::remainder(p.yaw_rad - to_chair, 2 * M_PI); };
  for (std::size_t i = tour.size() - 2 * n; i < tour.size(); ++i) {
    EXPECT_LT((tour[i].xy - stop).norm(), 1e-9) << i;
    EXPECT_LE(std::abs(offset(tour[i])), cfg.object_look_rad / 2 + 1e-9) << i;
    EXPECT_EQ(tour[i].tilt_up_rad > 0, i >= tour.size() - n) << i;
  }
  EXPECT_NEAR(offset(tour[tour.size() - n - 1]), cfg.object_look_rad / 2, 1e-9);
  EXPECT_NEAR(offset(tour.back()), -cfg.object_look_rad / 2, 1e-9);
}

TEST(TourVisibility, NoViewpointForAnObjectSeenFromARoomOrFromNowhere) {
  mesh::Scene scene = partitionedRoom();
  const CameraConfig camera;
  mesh::TourConfig cfg;
  cfg.object_viewpoints = false;
  const auto rooms_only = sceneTour(scene, cfg, camera, 1.0, 0.2);
  cfg.object_viewpoints = true;
  // Inside a cabinet, seen from nowhere: no viewpoint, the tour is the rooms' one.
  EXPECT_TRUE(samePoses(sceneTour(partitionedRoom(true), cfg, camera, 1.0, 0.2), rooms_only));
  cfg.object_view_max_m = 0.7;
  EXPECT_THROW(sceneTour(scene, cfg, camera, 1.0, 0.2), InputError);  // min 0.8 > max
  // Seen from the start (a room viewpoint): the chair moved west of the partition.
  cfg = mesh::TourConfig{};
  mesh::GtObject& chair = scene.ground_truth.objects.front();
  for (auto& v : scene.instances().back().vertices) v.x() -= 3.0f;
  chair.centroid.x() -= 3.0;
  chair.box.center = chair.centroid;
  EXPECT_EQ(sceneTour(scene, cfg, camera, 1.0, 0.2).size(), rooms_only.size());
}

}  // namespace
}  // namespace dsgx::render
