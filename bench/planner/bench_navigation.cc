// Decision-size workloads of the navigation part of the planner on an office-sized places graph
// (30 x 20 m = 600 m^2 like office_600: two rows of 6 x 8 m rooms with 1 m doors on a 4 m
// corridor; places on a 0.5 m grid with their exact clearance, 8-neighbour edges).
//
// BM_Decision: one decision = the places graph changed a little (one place moved, as the
//   map grows) -> PlaceGraphPaths::update, 30 viewpoints sampled for the places of one room,
//   the 31 x 31 cost matrix from cached place paths, the TSP (heuristic: 30 > 12). Counters:
//   decision_median_ms (thread CPU time: the machine is shared); baseline_ms = the same decision with a fresh A* per pair (no cache);
//   baseline_over_decision.
// BM_HeldKarpVsBruteForce: exact TSP on 9 viewpoints against the enumeration of 9! orders.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <random>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/tsp.h"
#include "dsgx/planner/viewpoints.h"

namespace dsgx::planner {
namespace {

struct Rect {
  Eigen::Vector2d lo, hi;
  double distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    return d.norm();
  }
};

std::vector<Rect> officeWalls() {
  std::vector<Rect> w;
  const double t = 0.1;
  for (double y : {8.0, 12.0}) {  // corridor walls, a 1 m door per room
    for (int r = 0; r < 5; ++r) {
      const double x0 = r * 6.0;
      w.push_back({{x0, y - t}, {x0 + 2.5, y + t}});
      w.push_back({{x0 + 3.5, y - t}, {x0 + 6.0, y + t}});
    }
  }
  for (int r = 1; r < 5; ++r) {  // walls between rooms
    w.push_back({{r * 6.0 - t, 0.0}, {r * 6.0 + t, 8.0}});
    w.push_back({{r * 6.0 - t, 12.0}, {r * 6.0 + t, 20.0}});
  }
  return w;
}

double clearance(const Eigen::Vector2d& p, const std::vector<Rect>& walls) {
  double d = std::min({p.x(), 30.0 - p.x(), p.y(), 20.0 - p.y()});
  for (const Rect& r : walls) d = std::min(d, r.distance(p));
  return d;
}

dsg::NodeId placeId(std::size_t i) { return dsg::NodeSymbol(dsg::layout::kPlacePrefix, i); }

dsg::SceneGraph officePlaces() {
  const auto walls = officeWalls();
  dsg::SceneGraph g;
  std::map<std::pair<int, int>, dsg::NodeId> ids;
  std::size_t next = 0;
  for (int i = 1; i < 60; ++i)
    for (int j = 1; j < 40; ++j) {
      const Eigen::Vector2d p(0.5 * i, 0.5 * j);
      const double r = clearance(p, walls);
      if (r < 0.15) continue;
      dsg::PlaceNodeAttributes a;
      a.position = {p.x(), p.y(), 1.0};
      a.distance = r;
      ids[{i, j}] = placeId(next++);
      g.addNode(dsg::layout::kPlaceLayer, ids[{i, j}], a);
    }
  for (const auto& [ij, id] : ids)
    for (const auto& [di, dj] : std::vector<std::pair<int, int>>{{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
      auto it = ids.find({ij.first + di, ij.second + dj});
      if (it == ids.end()) continue;
      const Eigen::Vector2d a = g.getNode(id).attributes().position.head<2>();
      const Eigen::Vector2d b = g.getNode(it->second).attributes().position.head<2>();
      double c = 1e9;
      for (int k = 0; k <= 4; ++k) c = std::min(c, clearance(a + (b - a) * (k / 4.0), walls));
      dsg::EdgeAttributes e;
      e.weighted = true;
      e.weight = c;
      g.addEdge(id, it->second, e);
    }
  return g;
}

// 30 targets: places of the room [6, 12] x [0, 8], every few, with seeded utilities.
std::vector<ViewTarget> roomTargets(const dsg::SceneGraph& g) {
  std::vector<ViewTarget> out;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.1, 3.0);
  std::size_t k = 0;
  for (dsg::NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto* a = g.getNode(id).as<dsg::PlaceNodeAttributes>();
    const Eigen::Vector3d p = a->position;
    if (p.x() < 6.5 || p.x() > 11.5 || p.y() < 0.5 || p.y() > 7.5) continue;
    if (k++ % 4 != 0 || out.size() >= 30) continue;
    out.push_back(ViewTarget::sphere(id, p, std::min(a->distance, 0.8), u(rng)));
  }
  return out;
}

struct Workload {
  dsg::SceneGraph graph = officePlaces();
  std::vector<ViewTarget> targets = roomTargets(graph);
  Pose2 robot{{3.0, 10.0}, 0.0};
};

std::vector<Viewpoint> sampleViewpoints(const Workload& w, const PlaceGraphPaths& paths) {
  ViewpointConfig vc;
  ViewpointSampler sampler(vc, &paths);
  std::vector<Viewpoint> vps;
  for (const ViewTarget& t : w.targets)
    if (auto s = sampler.sample(t, w.robot.xy, 0.0, 3.0)) vps.push_back(s->viewpoint);
  return vps;
}

// The same matrix from one uncached A* per pair.
TspProblem tourProblemByAStar(const PlaceGraphPaths& paths, const Pose2& robot,
                              const std::vector<Viewpoint>& vps, double turn_weight) {
  std::vector<Pose2> poses{robot};
  TspProblem p;
  p.utility.push_back(0.0);
  for (const Viewpoint& v : vps) {
    poses.push_back(v.pose);
    p.utility.push_back(v.utility);
  }
  const auto n = static_cast<Eigen::Index>(poses.size());
  p.cost = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 1; j < n; ++j) {
      if (i == j) continue;
      const auto a = paths.attach(poses[static_cast<std::size_t>(i)].xy);
      const auto b = paths.attach(poses[static_cast<std::size_t>(j)].xy);
      const auto path = a && b ? paths.aStar(*a, *b) : std::nullopt;
      if (!path) {
        p.cost(i, j) = std::numeric_limits<double>::infinity();
        continue;
      }
      const Pose2& pa = poses[static_cast<std::size_t>(i)];
      const Pose2& pb = poses[static_cast<std::size_t>(j)];
      const Eigen::Vector2d first = paths.findPlace(path->nodes.front())->xy;
      const Eigen::Vector2d last = paths.findPlace(path->nodes.back())->xy;
      const Eigen::Vector2d d = pb.xy - pa.xy;
      const double bearing = std::atan2(d.y(), d.x());
      p.cost(i, j) = legCost((first - pa.xy).norm() + path->length_m + (pb.xy - last).norm(),
                             pa.yaw_rad, bearing, bearing, pb.yaw_rad, turn_weight);
    }
  return p;
}

// CPU time of this thread [ms]: the machine is shared, so wall time would measure the others.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}
double msSince(double t0) { return cpuMs() - t0; }

void BM_Decision(benchmark::State& state) {
  Workload w;
  PlaceGraphPaths paths{PlaceGraphConfig{}};
  paths.update(w.graph);
  TspConfig tc;
  std::vector<double> times;
  std::size_t viewpoints = 0, step = 0;
  const auto ids = w.graph.nodeIds(dsg::layout::kPlaceLayer);
  for (auto _ : state) {
    // The map grew: one place far in the east wing moved a little.
    w.graph.getNode(ids[ids.size() - 1 - (step++ % 50)]).attributes().position.x() += 1e-3;
    const double t0 = cpuMs();
    paths.update(w.graph);
    const auto vps = sampleViewpoints(w, paths);
    const TspProblem p = tourProblem(paths, w.robot, vps, tc.turn_weight_m_per_rad);
    const TspSolution s = solveTour(p, tc);
    benchmark::DoNotOptimize(s.objective);
    times.push_back(msSince(t0));
    viewpoints = vps.size();
  }
  // Baseline in the same run: A* per pair, no cache, same viewpoints and TSP.
  const double t0 = cpuMs();
  const auto vps = sampleViewpoints(w, paths);
  const TspProblem p = tourProblemByAStar(paths, w.robot, vps, tc.turn_weight_m_per_rad);
  benchmark::DoNotOptimize(solveTour(p, tc).objective);
  const double baseline = msSince(t0);
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2), times.end());
  const double median = times[times.size() / 2];
  state.counters["places"] = static_cast<double>(paths.stats().places);
  state.counters["viewpoints"] = static_cast<double>(viewpoints);
  state.counters["decision_median_ms"] = median;
  state.counters["baseline_ms"] = baseline;
  state.counters["baseline_over_decision"] = baseline / median;
}
BENCHMARK(BM_Decision)->Unit(benchmark::kMillisecond)->Iterations(40);

TspProblem randomProblem(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 10.0), util(0.0, 5.0);
  std::vector<Eigen::Vector2d> xy;
  TspProblem p;
  for (std::size_t i = 0; i <= n; ++i) {
    xy.emplace_back(pos(rng), pos(rng));
    p.utility.push_back(i == 0 ? 0.0 : util(rng));
  }
  const auto m = static_cast<Eigen::Index>(n + 1);
  p.cost = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      p.cost(i, j) = (xy[static_cast<std::size_t>(i)] - xy[static_cast<std::size_t>(j)]).norm();
  return p;
}

void BM_HeldKarpVsBruteForce(benchmark::State& state) {
  const TspProblem p = randomProblem(9, 3);
  TspConfig tc;
  for (auto _ : state) benchmark::DoNotOptimize(solveTour(p, tc).objective);
  const double t0 = cpuMs();
  benchmark::DoNotOptimize(solveTourBruteForce(p, tc.utility_weight).objective);
  const double brute = msSince(t0);
  const double t1 = cpuMs();
  benchmark::DoNotOptimize(solveTour(p, tc).objective);
  const double exact = msSince(t1);
  state.counters["held_karp_ms"] = exact;
  state.counters["brute_force_ms"] = brute;
  state.counters["brute_over_held_karp"] = brute / exact;
}
BENCHMARK(BM_HeldKarpVsBruteForce)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dsgx::planner

BENCHMARK_MAIN();
