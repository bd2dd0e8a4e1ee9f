// One attach loop (objects/attach: ObjectExtractor::update attaches ~40 objects a frame) on a
// place layer of N places: 40 findNearestPlace scans (the brute-force reference) beside one
// PlaceLocator build plus the same 40 queries. Places: random centres over a 40 x 30 m floor at
// 0.3-1.5 m height, radii 0.3-1.5 m (an office's late place layer holds ~4000); queries 0.3-1.0 m
// from a random place (objects stand beside the free space). Counters: scan_us and locator_us
// (per loop, mean; build_us of it the build), scan_over_locator; the answers are checked equal.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <vector>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_locator.h"
#include "dsgx/places/place_queries.h"

namespace dsgx::places {
namespace {

constexpr int kQueriesPerLoop = 40;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Layer {
  dsg::SceneGraph graph;
  std::vector<Eigen::Vector3d> queries;
};

Layer randomLayer(int n) {
  std::mt19937 rng(7);
  auto u = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Layer l;
  std::vector<Eigen::Vector3d> centres;
  for (int i = 0; i < n; ++i) {
    dsg::PlaceNodeAttributes a;
    a.position = {u(0, 40), u(0, 30), u(0.3, 1.5)};
    a.distance = u(0.3, 1.5);
    centres.push_back(a.position);
    l.graph.addNode(dsg::layout::kPlaceLayer, dsg::NodeSymbol('p', static_cast<std::uint64_t>(i)), a);
  }
  for (int i = 0; i < 50 * kQueriesPerLoop; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(u(-1, 1), u(-1, 1), u(-0.3, 0.3)).normalized();
    l.queries.push_back(centres[rng() % centres.size()] + u(0.3, 1.0) * dir);
  }
  return l;
}

void BM_AttachLoop(benchmark::State& state) {
  const Layer l = randomLayer(static_cast<int>(state.range(0)));
  double scan_s = 0.0, locator_s = 0.0, build_s = 0.0;
  std::size_t loops = 0, q = 0;
  for (auto _ : state) {
    std::vector<std::optional<dsg::NodeId>> a, b;
    const std::size_t first = q;
    auto t = Clock::now();
    for (int i = 0; i < kQueriesPerLoop; ++i) a.push_back(findNearestPlace(l.graph, l.queries[q++ % l.queries.size()]));
    scan_s += since(t);
    q = first;
    t = Clock::now();
    const PlaceLocator locator(l.graph);
    build_s += since(t);
    for (int i = 0; i < kQueriesPerLoop; ++i) {
      const PlaceLocator::Place* p = locator.nearest(l.queries[q++ % l.queries.size()]);
      b.push_back(p ? std::optional<dsg::NodeId>(p->id) : std::nullopt);
    }
    locator_s += since(t);
    if (a != b) std::abort();  // the locator must answer as the scan
    benchmark::DoNotOptimize(b.data());
    ++loops;
  }
  state.counters["scan_us"] = 1e6 * scan_s / static_cast<double>(loops);
  state.counters["locator_us"] = 1e6 * locator_s / static_cast<double>(loops);
  state.counters["build_us"] = 1e6 * build_s / static_cast<double>(loops);
  state.counters["scan_over_locator"] = scan_s / locator_s;
}
BENCHMARK(BM_AttachLoop)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)->Arg(8000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dsgx::places

BENCHMARK_MAIN();
