#include "ompl_planner_2d.h"

#include <algorithm>
#include <mutex>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

namespace dsgx::planner::detail {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// A uniform sampler with its own seeded generator (OMPL's default draws its seed from a
// process-wide sequence, which would make a query's result depend on the queries before it).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

Eigen::Vector2d toEigen(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1]};
}

}  // namespace

std::optional<std::vector<Eigen::Vector2d>> planOmpl2d(const OmplQuery& q) {
  quietOmpl();
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  for (int i = 0; i < 2; ++i) {
    bounds.setLow(static_cast<unsigned>(i), q.lo[i]);
    bounds.setHigh(static_cast<unsigned>(i), std::max(q.hi[i], q.lo[i] + 1e-3));
  }
  space->setBounds(bounds);
  const std::uint32_t seed = q.seed == 0 ? 1u : q.seed;  // OMPL rejects a zero seed
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&q](const ob::State* s) { return q.valid(toEigen(s)); });
  const double extent = space->getMaximumExtent();
  si->setStateValidityCheckingResolution(std::clamp(q.check_resolution_m / extent, 1e-5, 0.5));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  start[0] = q.start.x();
  start[1] = q.start.y();
  goal[0] = q.goal.x();
  goal[1] = q.goal.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, 1e-6);

  auto rrt = std::make_shared<og::RRTConnect>(si);
  rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  rrt->setRange(q.range_m);
  rrt->setProblemDefinition(pdef);
  rrt->setup();
  ob::IterationTerminationCondition iterations(q.max_iterations);
  const ob::PlannerStatus status = rrt->solve(ob::plannerOrTerminationCondition(
      iterations, ob::timedPlannerTerminationCondition(q.time_limit_s)));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;

  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  SeededSimplifier simplifier(si, seed + 1);
  const auto steps = static_cast<unsigned>(q.simplify_steps);
  simplifier.reduceVertices(*path, steps);
  simplifier.shortcutPath(*path, steps);
  simplifier.reduceVertices(*path, steps);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) out.push_back(toEigen(path->getState(i)));
  return out;
}

}  // namespace dsgx::planner::detail
