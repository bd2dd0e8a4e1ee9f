#include "dsgx/baselines/baseline_navigation.h"

#include <memory>

namespace dsgx::baselines {

SharedSetup sharedSetup(const planner::DsgPlannerConfig& config) {
  SharedSetup s;
  s.navigation = config.navigation;
  s.clearance = config.clearance;
  s.place_graph = config.place_graph;
  s.camera = config.viewpoints;
  s.tsp = config.tsp;
  return s;
}

namespace {
SharedSetup validated(const SharedSetup& s) {
  config::validateConfig(s.camera, "planner.viewpoints");
  config::validateConfig(s.tsp, "planner.tsp");
  return s;
}
}  // namespace

BaselineNavigation::BaselineNavigation(const SharedSetup& setup, core::Timings* timings)
    : setup_(validated(setup)),
      places_(setup_.place_graph, timings),
      navigator_(setup_.navigation, timings) {}

void BaselineNavigation::sync(const planner::PlannerState& state) {
  places_.update(*state.graph);
  if (clearance_esdf_ != state.esdf || !clearance_) {
    clearance_ = std::make_unique<planner::EsdfClearance>(state.esdf->layer(), setup_.clearance);
    clearance_esdf_ = state.esdf;
  }
}

bool BaselineNavigation::acceptable(const Eigen::Vector2d& xy, double floor_z_m,
                                    bool check_esdf) const {
  if (!places_.inFreeSpace(xy)) return false;
  return !check_esdf || clearance_ == nullptr || clearance_->isFree(xy, floor_z_m);
}

double BaselineNavigation::pathLengthM(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                       double fallback_factor) {
  if (const auto leg = places_.leg(from, to)) return leg->length_m;
  return fallback_factor * (to - from).norm();
}

planner::NavigationResult BaselineNavigation::navigate(const planner::PlannerState& state,
                                                       const Eigen::Vector2d& to) {
  planner::NavigationMaps maps;
  maps.places = &places_;
  maps.clearance = clearance_.get();
  maps.ground_truth = state.ground_truth;
  maps.floor_z_m = state.floor_z_m;
  return navigator_.plan(state.robot.xy, to, maps);
}

}  // namespace dsgx::baselines
