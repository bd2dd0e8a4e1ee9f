// Sector-based viewpoints on the analytic room: view distance against a frustum oracle (the
// renderer's camera pose), the cap, the sector nearest the robot, rejection outside free
// space, blacklisting after N failures, nextSector, ESDF clearance and determinism.
#include <cmath>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "dsgx/planner/viewpoints.h"
#include "dsgx/render/camera.h"
#include "navigation_fixtures.h"
#include "target_memory.h"

namespace dsgx::planner {
namespace {

using testing::gridPlaces;

// Fraction of points on the sphere (centre c, radius r) inside the frustum of a camera at
// `cam` facing the centre horizontally, pitched down by `pitch`: tan bounds from the FoVs,
// positive depth beyond min range, within max range.
double fractionInView(const ViewpointConfig& cfg, const Eigen::Vector3d& cam, const Eigen::Vector3d& c,
                      double r, std::optional<double> pitch_rad = std::nullopt) {
  const double yaw = std::atan2(c.y() - cam.y(), c.x() - cam.x());
  const Eigen::Isometry3d T = render::sensorPose(cam, yaw, pitch_rad.value_or(cfg.camera_pitch_rad));
  const double th = std::tan(0.5 * cfg.horizontal_fov_deg * M_PI / 180);
  const double tv = std::tan(0.5 * cfg.vertical_fov_deg * M_PI / 180);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1);
  int in = 0, total = 4000;
  for (int i = 0; i < total; ++i) {
    const Eigen::Vector3d p = c + r * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d s = T.inverse() * p;
    if (s.z() > cfg.min_range_m && std::abs(s.x()) <= th * s.z() && std::abs(s.y()) <= tv * s.z() &&
        s.norm() <= cfg.max_range_m)
      ++in;
  }
  return static_cast<double>(in) / total;
}

struct ViewpointFixture : ::testing::Test {
  dsg::SceneGraph graph = gridPlaces(false);
  PlaceGraphPaths places{PlaceGraphConfig{}};
  void SetUp() override { places.update(graph); }
};

TEST_F(ViewpointFixture, ViewDistanceIsTwoAndAHalfRadiiForALevelCamera) {
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  ViewpointSampler sampler(cfg, &places);
  for (double r : {0.2, 0.5, 1.0}) {
    const ViewGeometry g = sampler.viewGeometry(r, 0.0, 100.0);
    EXPECT_NEAR(g.required_distance_m, r / std::sin(23.4 * M_PI / 180), 1e-6);
    EXPECT_NEAR(g.required_distance_m / r, 2.52, 0.01);
    EXPECT_TRUE(g.fully_in_view);
    EXPECT_DOUBLE_EQ(g.distance_m, g.required_distance_m);
  }
}

TEST_F(ViewpointFixture, ViewDistanceAgreesWithTheFrustumOracle) {
  ViewpointConfig cfg;  // pitched 0.2 rad down, camera 1 m above the floor
  ViewpointSampler sampler(cfg, &places);
  for (const auto& [r, z] : std::vector<std::pair<double, double>>{{0.5, 1.0}, {0.4, 0.4}, {0.8, 1.6}}) {
    const Eigen::Vector3d c(0.0, 0.0, z);
    const ViewGeometry g = sampler.viewGeometry(r, z - cfg.camera_height_m, 100.0);
    ASSERT_TRUE(std::isfinite(g.required_distance_m));
    const Eigen::Vector3d at(-g.required_distance_m - 1e-6, 0.0, cfg.camera_height_m);
    EXPECT_EQ(fractionInView(cfg, at, c, r), 1.0) << "r=" << r << " z=" << z;
    const Eigen::Vector3d closer(-0.95 * g.required_distance_m, 0.0, cfg.camera_height_m);
    EXPECT_LT(fractionInView(cfg, closer, c, r), 1.0) << "r=" << r << " z=" << z;
  }
}

TEST_F(ViewpointFixture, CappedDistanceReportsWhatIsInView) {
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  ViewpointSampler sampler(cfg, &places);
  const ViewGeometry g = sampler.viewGeometry(1.0, 0.0, 1.5);  // needs 2.52 m
  EXPECT_FALSE(g.fully_in_view);
  EXPECT_LE(g.distance_m, 1.5 + 1e-12);
  EXPECT_NEAR(g.in_view_radius_m, 1.5 * std::sin(23.4 * M_PI / 180), 1e-9);
  // The reported sphere is in view; the full one is not.
  const Eigen::Vector3d cam(-g.distance_m, 0.0, cfg.camera_height_m), c(0.0, 0.0, cfg.camera_height_m);
  EXPECT_EQ(fractionInView(cfg, cam, c, g.in_view_radius_m - 1e-6), 1.0);
  EXPECT_LT(fractionInView(cfg, cam, c, 1.0), 1.0);
  // The sensor's range caps too: a 4 m sphere needs 10.1 m.
  const ViewGeometry far = sampler.viewGeometry(4.0, 0.0, 100.0);
  EXPECT_FALSE(far.fully_in_view);
  EXPECT_LT(far.in_view_radius_m, 4.0);
}

// A chosen pitch aims at the centre while within [min, max]: the sphere is then in view from
// r / sin(vfov / 2) along the line of sight; clamped (a lamp high on a wall seen from close)
// the frustum oracle still holds at the required distance.
TEST_F(ViewpointFixture, ChosenPitchFramesTheSphere) {
  ViewpointConfig cfg;  // camera 1 m high, driving pitch 0.2 rad down, chosen within +-0.6
  ViewpointSampler sampler(cfg, &places);
  const double line_of_sight = 1.0 / std::sin(23.4 * M_PI / 180);  // per metre of radius
  for (const auto& [r, z] : std::vector<std::pair<double, double>>{
           {0.3, 1.8}, {0.5, 1.0}, {0.4, 0.4}, {0.15, 2.2}, {0.8, 1.6}, {0.2, 0.1}}) {
    const double dz = z - cfg.camera_height_m;
    const ViewGeometry g = sampler.viewGeometry(r, dz, 100.0, true);
    ASSERT_TRUE(std::isfinite(g.required_distance_m)) << "r=" << r << " z=" << z;
    EXPECT_GE(g.pitch_rad, cfg.min_pitch_rad - 1e-12);
    EXPECT_LE(g.pitch_rad, cfg.max_pitch_rad + 1e-12);
    const double aim = std::atan2(-dz, g.distance_m);
    if (aim > cfg.min_pitch_rad && aim < cfg.max_pitch_rad) {
      EXPECT_NEAR(g.pitch_rad, aim, 1e-12);
      EXPECT_NEAR(std::hypot(g.distance_m, dz), r * line_of_sight, 1e-6) << "r=" << r << " z=" << z;
    }
    const Eigen::Vector3d c(0.0, 0.0, z);
    const Eigen::Vector3d at(-g.required_distance_m - 1e-6, 0.0, cfg.camera_height_m);
    EXPECT_EQ(fractionInView(cfg, at, c, r, g.pitch_rad), 1.0) << "r=" << r << " z=" << z;
    // Closer, at the pitch chosen there, part of the sphere leaves the frustum.
    const double h = 0.95 * g.required_distance_m;
    const Eigen::Vector3d closer(-h, 0.0, cfg.camera_height_m);
    EXPECT_LT(fractionInView(cfg, closer, c, r, sampler.pitchAt(h, dz, true)), 1.0)
        << "r=" << r << " z=" << z;
  }
  // A high target: looking up frames it from nearer than the driving pitch can.
  const ViewGeometry fixed = sampler.viewGeometry(0.3, 0.8, 100.0);
  const ViewGeometry chosen = sampler.viewGeometry(0.3, 0.8, 100.0, true);
  EXPECT_LT(chosen.required_distance_m, fixed.required_distance_m - 0.5);
  EXPECT_LT(chosen.pitch_rad, 0.0);  // up
  EXPECT_DOUBLE_EQ(fixed.pitch_rad, cfg.camera_pitch_rad);
}

TEST_F(ViewpointFixture, PitchModeSelectsTheTargetsThatChooseAPitch) {
  const ViewTarget place = ViewTarget::sphere(testing::placeId(510), {3.0, 2.0, 1.0}, 0.3);
  const ViewTarget lamp = ViewTarget::box(testing::placeId(511), {3.0, 2.0, 1.3}, {0.1, 0.2, 0.25});
  const Eigen::Vector2d robot(1.0, 2.0);
  for (const char* mode : {"fixed", "objects", "needed", "all"}) {
    ViewpointConfig cfg;
    cfg.pitch_mode = mode;
    ViewpointSampler sampler(cfg, &places);
    const auto p = sampler.sample(place, robot, 0.0);
    const auto l = sampler.sample(lamp, robot, 0.0);
    ASSERT_TRUE(p && l) << mode;
    EXPECT_EQ(p->camera_pitch_rad.has_value(), std::string(mode) == "all") << mode;
    EXPECT_EQ(l->camera_pitch_rad.has_value(), std::string(mode) != "fixed") << mode;
    if (l->camera_pitch_rad) {
      EXPECT_LT(*l->camera_pitch_rad, 0.0) << mode;  // the lamp is above the camera
      EXPECT_DOUBLE_EQ(*l->camera_pitch_rad, l->geometry.pitch_rad);
    }
  }
  // "needed": a place high in a small room (cap 2.5 m), which the driving pitch cannot frame
  // there (its top, 2.7 m, needs ~8 m), tilts; the low place above is framed and does not.
  const ViewTarget high = ViewTarget::sphere(testing::placeId(512), {3.0, 2.0, 1.9}, 0.8);
  for (const char* mode : {"objects", "needed"}) {
    ViewpointConfig cfg;
    cfg.pitch_mode = mode;
    ViewpointSampler sampler(cfg, &places);
    ASSERT_FALSE(sampler.viewGeometry(0.8, 0.9, 2.5).fully_in_view);
    const auto h = sampler.sample(high, robot, 0.0, 2.5);
    ASSERT_TRUE(h) << mode;
    EXPECT_EQ(h->camera_pitch_rad.has_value(), std::string(mode) == "needed") << mode;
    EXPECT_EQ(h->geometry.fully_in_view, std::string(mode) == "needed") << mode;
    if (h->camera_pitch_rad) {
      EXPECT_LT(*h->camera_pitch_rad, 0.0) << mode;  // up
    }
  }
}

TEST_F(ViewpointFixture, SamplesTheSectorNearestTheRobot) {
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  ViewpointSampler sampler(cfg, &places);
  const ViewTarget t = ViewTarget::sphere(testing::placeId(500), {3.0, 2.0, 1.0}, 0.4, 2.0);
  const double width = 2 * M_PI / cfg.num_sectors;
  for (double bearing : {0.1, 1.0, 2.0, 3.0, -2.5, -0.7}) {
    sampler.reset(t.id);
    const Eigen::Vector2d robot = t.centre.head<2>() + 2.0 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    const auto s = sampler.sample(t, robot, 0.0);
    ASSERT_TRUE(s);
    const int expected = static_cast<int>(std::floor(std::fmod(bearing + 2 * M_PI, 2 * M_PI) / width));
    EXPECT_EQ(s->sector, expected) << "bearing " << bearing;
    const Eigen::Vector2d d = s->viewpoint.pose.xy - t.centre.head<2>();
    double phi = std::atan2(d.y(), d.x());
    if (phi < 0) phi += 2 * M_PI;
    EXPECT_GE(phi, expected * width - 1e-9);
    EXPECT_LE(phi, (expected + 1) * width + 1e-9);
    EXPECT_NEAR(d.norm(), 0.4 / std::sin(23.4 * M_PI / 180), 1e-6);  // on the arc
    // Faces the target.
    EXPECT_NEAR(std::cos(s->viewpoint.pose.yaw_rad - std::atan2(-d.y(), -d.x())), 1.0, 1e-12);
    EXPECT_EQ(s->viewpoint.target, t.id);
    EXPECT_DOUBLE_EQ(s->viewpoint.utility, 2.0);
    EXPECT_TRUE(places.inFreeSpace(s->viewpoint.pose.xy, t.id));
  }
}

TEST_F(ViewpointFixture, RejectsOutsideFreeSpaceAndBlacklistsAfterNFailures) {
  // Places of radius 0.35 m only for x <= 3: free space ends at x = 3.35, so the east of a
  // target at x = 3.2 is not observed free space.
  const dsg::SceneGraph west = gridPlaces(false, 0.15, 0.0, 3.0, 0.35);
  PlaceGraphPaths west_places{PlaceGraphConfig{}};
  west_places.update(west);
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  cfg.max_failures_per_sector = 5;
  ViewpointSampler sampler(cfg, &west_places);
  const ViewTarget t = ViewTarget::sphere(testing::placeId(500), {3.2, 2.0, 1.0}, 0.6);
  const Eigen::Vector2d robot(5.5, 2.1);  // east, bearing ~0.05 rad: sector 0 first
  const auto s = sampler.sample(t, robot, 0.0);
  ASSERT_TRUE(s);
  const SectorState* st = sampler.findSectors(t.id);
  ASSERT_NE(st, nullptr);
  EXPECT_TRUE(st->blacklisted.count(0));   // nearest sector: all 5 samples east of x = 3.6
  EXPECT_TRUE(st->blacklisted.count(7));   // next nearest (bearing just below 0)
  EXPECT_FALSE(st->blacklisted.count(s->sector));
  EXPECT_TRUE(west_places.inFreeSpace(s->viewpoint.pose.xy, t.id));
  EXPECT_LE(s->viewpoint.pose.xy.x(), 3.35 + 1e-9);
  // The order of sectors tried follows proximity: the accepted one is the first not blacklisted.
  for (int k : sampler.sectorsByProximity(t.centre.head<2>(), robot)) {
    if (st->blacklisted.count(k)) continue;
    EXPECT_EQ(k, s->sector);
    break;
  }
  // With no place other than the target, every sector ends blacklisted.
  dsg::SceneGraph lone;
  testing::addPlace(lone, t.id, t.centre, 0.6);
  PlaceGraphPaths lone_places{PlaceGraphConfig{}};
  lone_places.update(lone);
  ViewpointSampler lonely(cfg, &lone_places);
  EXPECT_FALSE(lonely.sample(t, robot, 0.0));
  EXPECT_EQ(lonely.findSectors(t.id)->blacklisted.size(), static_cast<std::size_t>(cfg.num_sectors));
}

TEST_F(ViewpointFixture, NextSectorAfterAVisit) {
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  ViewpointSampler sampler(cfg, &places);
  const ViewTarget t = ViewTarget::sphere(testing::placeId(500), {3.0, 2.0, 1.0}, 0.3);
  const Eigen::Vector2d robot(1.0, 2.1);
  const auto first = sampler.sample(t, robot, 0.0);
  ASSERT_TRUE(first);
  EXPECT_EQ(sampler.sample(t, robot, 0.0)->sector, first->sector);  // repeatable
  const auto second = sampler.nextSector(t, first->viewpoint.pose.xy, 0.0);
  ASSERT_TRUE(second);
  EXPECT_NE(second->sector, first->sector);
  EXPECT_TRUE(sampler.findSectors(t.id)->visited.count(first->sector));
  // The next sector is the nearest remaining one to where the robot now stands.
  const auto order = sampler.sectorsByProximity(t.centre.head<2>(), first->viewpoint.pose.xy);
  EXPECT_EQ(order[0], first->sector);
  EXPECT_EQ(second->sector, order[1]);
  // Visiting every sector exhausts the target.
  std::optional<ViewpointSample> s = second;
  int visits = 2;
  while ((s = sampler.nextSector(t, s->viewpoint.pose.xy, 0.0))) ++visits;
  EXPECT_EQ(visits, cfg.num_sectors);
}

TEST_F(ViewpointFixture, EsdfClearanceRejectsViewpointsNearWalls) {
  const testing::AnalyticRoom room(false);
  const EsdfClearance clear(room.esdf->layer(), ClearanceConfig{});
  // One big sphere claims the whole room as free: only the ESDF can reject the walls' margin.
  dsg::SceneGraph big;
  testing::addPlace(big, testing::placeId(0), {3.0, 2.0, 1.0}, 5.0);
  PlaceGraphPaths big_places{PlaceGraphConfig{}};
  big_places.update(big);
  ViewpointConfig cfg;
  cfg.camera_pitch_rad = 0.0;
  ViewpointSampler with(cfg, &big_places, &clear), without(cfg, &big_places);
  // A target by the south wall with a 1.26 m arc: the south sectors put the robot in the wall.
  const ViewTarget t = ViewTarget::sphere(testing::placeId(500), {3.0, 0.6, 1.0}, 0.5);
  const Eigen::Vector2d robot(3.0, -3.0);  // "south" of it, bearing -pi/2
  const auto a = without.sample(t, robot, 0.0);
  const auto b = with.sample(t, robot, 0.0);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(clear.isFree(a->viewpoint.pose.xy, 0.0));
  EXPECT_TRUE(clear.isFree(b->viewpoint.pose.xy, 0.0));
  EXPECT_GE(testing::horizontalClearance(b->viewpoint.pose.xy, false), 0.25 - 0.1);
  EXPECT_FALSE(with.findSectors(t.id)->blacklisted.empty());
}

TEST_F(ViewpointFixture, DeterministicAndOrderIndependent) {
  ViewpointConfig cfg;
  const ViewTarget a = ViewTarget::sphere(testing::placeId(501), {2.0, 2.0, 1.0}, 0.3);
  const ViewTarget b = ViewTarget::box(testing::placeId(502), {4.0, 1.5, 0.5}, {0.6, 0.4, 0.8});
  EXPECT_NEAR(b.radius_m, 0.5 * std::sqrt(0.36 + 0.16 + 0.64), 1e-12);
  const Eigen::Vector2d robot(1.0, 1.0);
  ViewpointSampler s1(cfg, &places), s2(cfg, &places);
  const auto a1 = s1.sample(a, robot, 0.0), b1 = s1.sample(b, robot, 0.0);
  const auto b2 = s2.sample(b, robot, 0.0), a2 = s2.sample(a, robot, 0.0);
  ASSERT_TRUE(a1 && b1 && a2 && b2);
  EXPECT_EQ(a1->viewpoint.pose.xy, a2->viewpoint.pose.xy);
  EXPECT_EQ(b1->viewpoint.pose.xy, b2->viewpoint.pose.xy);
  cfg.seed = 2;
  ViewpointSampler s3(cfg, &places);
  EXPECT_NE(s3.sample(a, robot, 0.0)->viewpoint.pose.xy, a1->viewpoint.pose.xy);
}

TEST(ViewpointSampler, BadConfigNamesTheKey) {
  PlaceGraphPaths places{PlaceGraphConfig{}};
  ViewpointConfig cfg;
  cfg.num_sectors = 0;
  try {
    ViewpointSampler s(cfg, &places);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoints.num_sectors"), std::string::npos);
  }
  EXPECT_THROW(ViewpointSampler(ViewpointConfig{}, nullptr), InputError);
  cfg = ViewpointConfig{};
  cfg.pitch_mode = "sometimes";
  EXPECT_THROW(ViewpointSampler(cfg, &places), InputError);
  cfg = ViewpointConfig{};
  cfg.min_pitch_rad = 0.5;
  cfg.max_pitch_rad = 0.1;
  try {
    ViewpointSampler s(cfg, &places);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoints.min_pitch_rad"), std::string::npos);
  }
}


// TargetMemory (planner/src/target_memory.h): DsgPlanner's visits are kept by where a target
// is, so a place re-extracted under a new id at the same spot is the visited target again.
TEST(TargetMemory, AReExtractedPlaceIsTheRememberedTarget) {
  detail::TargetMemory memory(0.5, 1.0);
  const ViewTarget visited = ViewTarget::sphere(101, {2.0, 1.0, 1.0}, 0.3);
  EXPECT_EQ(memory.canonicalId(visited), 101u);  // nothing remembered: its own id
  memory.remember(101, visited);
  // The same spot under a new id (moved 0.4 m < 0.5 m) is 101; 0.6 m away it is not.
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(205, {2.4, 1.0, 1.0}, 0.3)), 101u);
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(206, {2.6, 1.0, 1.0}, 0.3)), 206u);
  // An object at the place's centre is another kind of target.
  EXPECT_EQ(memory.canonicalId(ViewTarget::box(207, {2.0, 1.0, 1.0}, {0.2, 0.2, 0.2})), 207u);
  EXPECT_EQ(memory.size(), 1u);
}

TEST(TargetMemory, LargeSpheresMatchWhenEachCentreIsInsideTheOther) {
  const ViewTarget tall = ViewTarget::sphere(10, {5.0, 2.5, 2.0}, 1.2);
  const ViewTarget near = ViewTarget::sphere(11, {5.0, 3.4, 1.6}, 1.0);  // 0.985 m away
  detail::TargetMemory whole(0.5, 1.0), half(0.5, 0.5);
  whole.remember(10, tall);
  half.remember(10, tall);
  EXPECT_EQ(whole.canonicalId(near), 10u);  // 0.985 < min(1.2, 1.0)
  EXPECT_EQ(half.canonicalId(near), 11u);   // 0.985 > 0.5 x 1.0
  // A small place 0.985 m from the tall one's centre: the smaller radius decides.
  EXPECT_EQ(whole.canonicalId(ViewTarget::sphere(12, {5.0, 3.4, 1.6}, 0.3)), 12u);
}

TEST(TargetMemory, NearestEntryWinsAndEntriesKeepTheirFirstCentre) {
  detail::TargetMemory memory(0.6, 1.0);
  memory.remember(7, ViewTarget::sphere(7, {0.0, 0.0, 1.0}, 0.2));
  memory.remember(3, ViewTarget::sphere(3, {1.0, 0.0, 1.0}, 0.2));
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(20, {0.25, 0.0, 1.0}, 0.2)), 7u);
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(21, {0.75, 0.0, 1.0}, 0.2)), 3u);
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(22, {0.5, 0.0, 1.0}, 0.2)), 3u);  // tie: lower id
  // Remembering a moved target under its entry's id does not move the entry.
  memory.remember(7, ViewTarget::sphere(7, {-0.5, 0.0, 1.0}, 0.2));
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(23, {-0.75, 0.0, 1.0}, 0.2)), 23u);
  // A remembered id is always itself, wherever the node is now.
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(3, {9.0, 9.0, 1.0}, 0.2)), 3u);
}

// A frontier cluster remembered under its own key (frontierKey, frontier_own_memory) is
// another kind of target than the place it attaches to: a visit of the doorway place leaves
// the cluster of the room behind it unvisited, and the other way round.
TEST(TargetMemory, AFrontierClusterIsNotThePlaceItAttachesTo) {
  detail::TargetMemory memory(0.5, 1.0);
  const dsg::NodeId place = dsg::NodeSymbol(dsg::layout::kPlacePrefix, 4);
  memory.remember(place, ViewTarget::sphere(place, {2.0, 1.0, 1.0}, 0.9));
  const dsg::NodeId key = detail::frontierKey(place);
  EXPECT_NE(key, place);
  EXPECT_EQ(dsg::NodeSymbol(key).index(), 4u);
  // 0.3 m from the place's centre: the place itself, but not the cluster.
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(dsg::NodeSymbol(dsg::layout::kPlacePrefix, 9),
                                                  {2.3, 1.0, 1.0}, 0.5)),
            place);
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(key, {2.3, 1.0, 1.0}, 0.5)), key);
  // Clusters match clusters as places match places.
  memory.remember(key, ViewTarget::sphere(key, {2.3, 1.0, 1.0}, 0.5));
  const dsg::NodeId other = detail::frontierKey(dsg::NodeSymbol(dsg::layout::kPlacePrefix, 12));
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(other, {2.6, 1.0, 1.0}, 0.5)), key);
  EXPECT_EQ(memory.canonicalId(ViewTarget::sphere(other, {3.2, 1.0, 1.0}, 0.5)), other);
}

}  // namespace
}  // namespace dsgx::planner
