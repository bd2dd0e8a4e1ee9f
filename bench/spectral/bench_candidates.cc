// Candidate evaluation for the planner's trajectory term: the D-opt of N hallucinated branches
// (10–20 new nodes each) of a ~1000-keyframe agent graph, by the low-rank update of
// low_rank_dopt.h against refactorising each augmented reduced Laplacian.
//
//   ours          the current graph's factorisation (pattern, analysis, numeric: the graph is
//                 new at each decision) + N low-rank updates (column cache empty per batch)
//   numeric       the same factorisation of the current graph (for D_before) + N numeric
//                 factorisations of the augmented graphs, their patterns and CHOLMOD symbolic
//                 analyses prepared outside the timer (the fair baseline)
//   full          the same with pattern + symbolic analysis per candidate (as the thesis did)
// Counters (process CPU time): ours_ms, numeric_ms, full_ms per batch, ratio = numeric / ours, ratio_full,
// ratio_candidates = numeric refactorisations / low-rank updates (the shared base
// factorisation, base_ms, left out of both),
// per_candidate_us (ours, updates only), max_rel_err (|D_ours − D_numeric| / D),
// solves_per_candidate (factor solves after the column cache), closures_per_candidate.
// The graph and the candidates are synthetic and seeded (no ../shared needed).
#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "dsgx/spectral/agent_graph.h"
#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/hallucination.h"
#include "dsgx/spectral/low_rank_dopt.h"

namespace dsgx::spectral {
namespace {

constexpr double kGridM = 3.0;  // waypoint spacing of the synthetic building
constexpr int kGridCells = 10;  // 10 × 10 waypoints: a 27 m × 27 m floor

// Drives between neighbouring waypoints of a grid (random walk, seeded), turning in place
// then driving in 5 cm steps, until the graph has `keyframes` keyframes.
struct Tour {
  AgentGraph graph;
  Eigen::Vector2i cell{0, 0};
  Pose2 robot;
};

void driveTo(Tour& t, const Eigen::Vector2d& goal) {
  const Eigen::Vector2d step = goal - t.robot.xy;
  const double yaw = std::atan2(step.y(), step.x());
  const double turn = wrapAngle(yaw - t.robot.yaw_rad);
  const int turns = static_cast<int>(std::ceil(std::abs(turn) / 0.02));
  const double yaw0 = t.robot.yaw_rad;
  for (int i = 1; i <= turns; ++i) {
    t.robot.yaw_rad = wrapAngle(yaw0 + turn * i / turns);
    t.graph.addPose(t.robot);
  }
  const Eigen::Vector2d start = t.robot.xy;
  const int steps = static_cast<int>(std::ceil(step.norm() / 0.05));
  for (int i = 1; i <= steps; ++i) {
    t.robot.xy = start + step * (static_cast<double>(i) / steps);
    t.graph.addPose(t.robot);
  }
}

std::vector<Eigen::Vector2i> moves() { return {{1, 0}, {-1, 0}, {0, 1}, {0, -1}}; }

Eigen::Vector2i randomNeighbour(const Eigen::Vector2i& c, std::mt19937_64& rng) {
  std::vector<Eigen::Vector2i> ok;
  for (const auto& m : moves()) {
    const Eigen::Vector2i n = c + m;
    if (n.x() >= 0 && n.y() >= 0 && n.x() < kGridCells && n.y() < kGridCells) ok.push_back(n);
  }
  return ok[std::uniform_int_distribution<std::size_t>(0, ok.size() - 1)(rng)];
}

std::unique_ptr<Tour> makeTour(std::size_t keyframes, std::uint64_t seed) {
  auto t = std::make_unique<Tour>();
  std::mt19937_64 rng(seed);
  t->graph.addPose(t->robot);
  while (t->graph.numKeyframes() < keyframes) {
    t->cell = randomNeighbour(t->cell, rng);
    driveTo(*t, kGridM * t->cell.cast<double>());
  }
  return t;
}

// Candidate paths: 2–4 grid moves from the robot, kept when they hallucinate 10–20 nodes.
std::vector<Branch> makeBranches(const Tour& t, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Branch> out;
  while (out.size() < count) {
    std::vector<Eigen::Vector2d> way{t.robot.xy};
    Eigen::Vector2i c = t.cell;
    const int hops = std::uniform_int_distribution<int>(2, 4)(rng);
    for (int h = 0; h < hops; ++h) {
      c = randomNeighbour(c, rng);
      way.push_back(kGridM * c.cast<double>());
    }
    Branch b = hallucinate(t.graph, posesAlongPolyline(way, t.robot.yaw_rad));
    if (b.numNodes() >= 10 && b.numNodes() <= 20) out.push_back(std::move(b));
  }
  return out;
}

// Process CPU time of f (all threads): on the shared 2-core machine wall time includes other
// processes' turns, which made single-candidate ratios swing by 1.6× between runs.
double cpuNow() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double seconds(const std::function<void()>& f) {
  const double t0 = cpuNow();
  f();
  return cpuNow() - t0;
}

void BM_Candidates(benchmark::State& state) {
  const auto keyframes = static_cast<std::size_t>(state.range(0));
  const auto count = static_cast<std::size_t>(state.range(1));
  const auto tour = makeTour(keyframes, 7);
  const AgentGraph& g = tour->graph;
  const std::vector<Branch> branches = makeBranches(*tour, count, 11);
  const EdgeEnds ends = edgeEnds(g.poseGraph());
  // Baseline matrices: pattern + symbolic analysis done here, outside the timer.
  std::vector<std::unique_ptr<BlockGraphMatrix>> augmented;
  std::vector<std::vector<double>> aug_weights;
  for (const Branch& b : branches) {
    EdgeEnds e = ends;
    std::vector<double> w = g.edgeWeights();
    for (const BranchEdge& be : b.edges) {
      e.emplace_back(be.from, be.to);
      w.push_back(be.weight);
    }
    augmented.push_back(std::make_unique<BlockGraphMatrix>(g.numKeyframes() + b.numNodes(), 1, e));
    augmented.back()->setWeights(w);
    augmented.back()->factorize();  // first call: symbolic analysis
    aug_weights.push_back(std::move(w));
  }

  std::vector<double> ours_d(count), numeric_d(count);
  double ours_s = 0.0, updates_s = 0.0, numeric_s = 0.0, numeric_base_s = 0.0, full_s = 0.0;
  int batches = 0;
  std::size_t solves = 0, closures = 0;
  for (const Branch& b : branches) closures += b.numLoopClosures();
  for (auto _ : state) {
    ours_s += seconds([&] {
      DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
      updates_s += seconds([&] {
        for (std::size_t i = 0; i < count; ++i) {
          const DOptUpdate u = ev.evaluate(branches[i]);
          ours_d[i] = u.d_opt();
          solves += u.new_solves;
        }
      });
    });
    numeric_s += seconds([&] {
      numeric_base_s += seconds([&] {
        BlockGraphMatrix base(g.numKeyframes(), 1, ends);  // D_before: a new graph per decision
        base.setWeights(g.edgeWeights());
        base.factorize();
        benchmark::DoNotOptimize(base.logDetReduced());
      });
      for (std::size_t i = 0; i < count; ++i) {
        augmented[i]->setWeights(aug_weights[i]);
        augmented[i]->factorize();
        numeric_d[i] = std::exp(
            logDOptFromLogDet(augmented[i]->numNodes(), augmented[i]->logDetReduced()));
      }
    });
    full_s += seconds([&] {
      DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
      benchmark::DoNotOptimize(ev.logDetReduced());
      for (std::size_t i = 0; i < count; ++i)
        benchmark::DoNotOptimize(refactorizedLogDetReduced(
            g.numKeyframes(), ends, g.edgeWeights(), branches[i].numNodes(),
            weightedEdges(branches[i])));
    });
    ++batches;
  }
  double max_err = 0.0;
  for (std::size_t i = 0; i < count; ++i)
    max_err = std::max(max_err, std::abs(ours_d[i] - numeric_d[i]) / numeric_d[i]);
  state.counters["nodes"] = static_cast<double>(g.numKeyframes());
  state.counters["loop_closures"] = static_cast<double>(g.numLoopClosures());
  state.counters["ours_ms"] = 1e3 * ours_s / batches;
  state.counters["numeric_ms"] = 1e3 * numeric_s / batches;
  state.counters["full_ms"] = 1e3 * full_s / batches;
  state.counters["ratio"] = numeric_s / ours_s;
  state.counters["ratio_full"] = full_s / ours_s;
  // Candidate evaluation alone (the base factorisation, which both need for D_before, left out):
  // N low-rank updates against N numeric refactorisations.
  state.counters["ratio_candidates"] = (numeric_s - numeric_base_s) / updates_s;
  state.counters["base_ms"] = 1e3 * numeric_base_s / batches;
  state.counters["per_candidate_us"] = 1e6 * updates_s / batches / static_cast<double>(count);
  state.counters["max_rel_err"] = max_err;
  state.counters["solves_per_candidate"] =
      static_cast<double>(solves) / batches / static_cast<double>(count);
  state.counters["closures_per_candidate"] =
      static_cast<double>(closures) / static_cast<double>(count);
}
BENCHMARK(BM_Candidates)
    ->Name("Candidates")
    ->ArgNames({"keyframes", "candidates"})
    ->Args({1000, 1})
    ->Args({1000, 10})
    ->Args({1000, 30})
    ->Args({1000, 100})
    ->Args({4000, 30})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dsgx::spectral

BENCHMARK_MAIN();
