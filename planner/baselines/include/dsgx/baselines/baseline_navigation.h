#pragma once
// What every baseline shares with the DSG planner: the places-graph paths, the ESDF clearance
// check and the Navigator, built from the DSG planner's own navigation, clearance and
// place-graph sections (app::plannerConfig), plus its camera model (viewpoints section) and
// TSP settings, so that only the decision differs between strategies.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/timing.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/navigator.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/traversability.h"
#include "dsgx/planner/tsp.h"
#include "dsgx/planner/viewpoints.h"

namespace dsgx::baselines {

// The sections of DsgPlannerConfig the baselines reuse.
struct SharedSetup {
  planner::NavigationConfig navigation;
  planner::ClearanceConfig clearance;
  planner::PlaceGraphConfig place_graph;
  planner::ViewpointConfig camera;  // FoV, range, camera height and pitch (the sensor's)
  planner::TspConfig tsp;
};
SharedSetup sharedSetup(const planner::DsgPlannerConfig& config);

// Owns the shared navigation objects and keeps them in sync with the planner state.
class BaselineNavigation {
 public:
  // Throws InputError naming "planner.<section>.<key>" on a bad section.
  explicit BaselineNavigation(const SharedSetup& setup, core::Timings* timings = nullptr);

  // Syncs the places graph and (re)binds the clearance check to the state's ESDF.
  void sync(const planner::PlannerState& state);

  // Observed free space with robot clearance: inside a place's sphere (as the DSG planner's
  // viewpoints) and, when `check_esdf`, the ESDF column clear of the robot.
  bool acceptable(const Eigen::Vector2d& xy, double floor_z_m, bool check_esdf = true) const;
  // Path length estimate [m]: over the places graph when both ends attach and connect, else the
  // straight line times `fallback_factor`.
  double pathLengthM(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                     double fallback_factor = 1.5);
  // The executed path (Navigator::plan in the configured mode).
  planner::NavigationResult navigate(const planner::PlannerState& state, const Eigen::Vector2d& to);

  planner::PlaceGraphPaths& places() { return places_; }
  const planner::EsdfClearance* clearance() const { return clearance_.get(); }
  const SharedSetup& setup() const { return setup_; }

 private:
  SharedSetup setup_;
  planner::PlaceGraphPaths places_;
  planner::Navigator navigator_;
  std::unique_ptr<planner::EsdfClearance> clearance_;
  const places::EsdfIntegrator* clearance_esdf_ = nullptr;
};

}  // namespace dsgx::baselines
