#pragma once
// The exploring robot's SE(2) pose graph: keyframes, odometry edges and simulated loop
// closures, kept as a spectral::PoseGraph (node id = keyframe index) plus the Laplacian D-opt
// weight of every edge (γ_j = ‖Φ_j‖₀, thesis eq. 4.34/4.37).
//
// Keyframes: the first pose fed, then every pose that moved ≥ keyframe_distance_m or turned
// ≥ keyframe_angle_rad since the last keyframe.
//
// Odometry edges (last keyframe → new keyframe): relative pose from the fed poses (mapping uses
// ground-truth poses), information = Σ⁻¹ with Σ the thesis's eq. 5.1 covariance
//   Σ0 = [0.04 0.001 0; 0.001 0.04 0; 0 0 0.008]   (m², m², rad²)
// which the thesis takes as constant per edge. An optional motion-dependent term (zero by
// default) adds var_per_m·d to the x and y variances and var_yaw_per_rad·|Δθ| to the heading
// variance, d = straight-line distance and Δθ = heading change of the edge.
//
// Loop closures (the simulator's stand-in for place recognition, thesis §5.1.1.3 "within 2 m"
// and "a minimum overlap of 15 % between the area previously sensed from n_c and that sensed
// from n_p"): a new keyframe k closes a loop with an older keyframe c when
//   ‖xy_k − xy_c‖ ≤ loop_closure.radius_m,
//   |wrap(θ_k − θ_c)| ≤ loop_closure.max_yaw_diff_rad  (a cheap pre-filter),
//   ω = viewOverlap(k, c) ≥ loop_closure.min_overlap     (the two views share ≥ 15 % of k's
//                                                        view sector, below), and
//   travel_k − travel_c ≥ loop_closure.min_travel_m    (the robot left and came back: excludes
//                                                        its neighbours on the same pass and
//                                                        keyframes of an in-place turn);
// the max_per_keyframe nearest such c (ties by index) are connected. Relative pose from the
// (ground-truth) poses, information ω · diag(1/σ_xy², 1/σ_xy², 1/σ_yaw²): a registration
// over a shared view of share ω constrains the pose as ω independent full-view registrations
// would (information adds over the shared features), so a barely overlapping closure is
// weaker than a full re-observation.
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/config_fields.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

// A ground robot's pose: position [m] and heading [rad], world frame.
struct Pose2 {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

// Angle wrapped to (−π, π].
double wrapAngle(double angle_rad);

// Odometry noise of one keyframe-to-keyframe edge (eq. 5.1 plus an optional motion term).
struct OdometryNoiseConfig {
  double var_x_m2 = 0.04;
  double cov_xy_m2 = 0.001;
  double var_y_m2 = 0.04;
  double var_yaw_rad2 = 0.008;
  double var_per_m_m = 0.0;            // added to var_x and var_y per metre of the edge [m²/m]
  double var_yaw_per_rad_rad = 0.0;    // added to var_yaw per radian turned [rad²/rad]

  template <class V, class Range = config::Range>
  void declare(V& v) {
    v.field("var_x_m2", var_x_m2, "eq. 5.1 variance of x", Range{1e-9, 100.0});
    v.field("cov_xy_m2", cov_xy_m2, "eq. 5.1 covariance of x and y", Range{-100.0, 100.0});
    v.field("var_y_m2", var_y_m2, "eq. 5.1 variance of y", Range{1e-9, 100.0});
    v.field("var_yaw_rad2", var_yaw_rad2, "eq. 5.1 variance of the heading", Range{1e-9, 100.0});
    v.field("var_per_m_m", var_per_m_m, "extra x/y variance per metre travelled",
            Range{0.0, 100.0});
    v.field("var_yaw_per_rad_rad", var_yaw_per_rad_rad, "extra heading variance per radian turned",
            Range{0.0, 100.0});
  }
  void validate() const;  // ranges and positive definiteness of Σ0
};

// Σ of an edge that moves `distance_m` and turns `turn_rad` (3×3 over x, y, θ).
Eigen::Matrix3d odometryCovariance(const OdometryNoiseConfig& noise, double distance_m,
                                   double turn_rad);
// Σ⁻¹ of the same edge.
Eigen::Matrix3d odometryInformation(const OdometryNoiseConfig& noise, double distance_m,
                                    double turn_rad);

struct LoopClosureConfig {
  double radius_m = 2.0;             // thesis §5.1.1.3: "Euclidean distance less than 2 m"
  double max_yaw_diff_rad = 1.0472;  // pre-filter: heading difference ≤ the 60° sensor FoV
  double min_overlap = 0.15;         // thesis §5.1.1.3: shared share of the view sector
  double view_range_m = 3.0;         // view sector radius (useful registration range) [m]
  double view_fov_rad = 1.0472;      // view sector angle (the camera's horizontal FoV) [rad]
  double min_travel_m = 5.0;         // path length between the two keyframes
  int max_per_keyframe = 1;          // nearest candidates connected per new keyframe
  double sigma_xy_m = 0.05;          // loop-closure standard deviations
  double sigma_yaw_rad = 0.02;

  template <class V, class Range = config::Range>
  void declare(V& v) {
    v.field("radius_m", radius_m, "max distance between loop-closing keyframes", Range{0.01, 100.0});
    v.field("max_yaw_diff_rad", max_yaw_diff_rad, "max heading difference (overlapping views)",
            Range{0.0, 3.14159266});
    v.field("min_overlap", min_overlap, "min shared share of the view sector", Range{0.0, 1.0});
    v.field("view_range_m", view_range_m, "view sector radius for the overlap [m]",
            Range{0.01, 100.0});
    v.field("view_fov_rad", view_fov_rad, "view sector angle for the overlap [rad]",
            Range{0.01, 6.2831853});
    v.field("min_travel_m", min_travel_m, "min path length between loop-closing keyframes",
            Range{0.0, 1e6});
    v.field("max_per_keyframe", max_per_keyframe, "loop closures per new keyframe", Range{0, 100});
    v.field("sigma_xy_m", sigma_xy_m, "loop-closure position std dev", Range{1e-6, 100.0});
    v.field("sigma_yaw_rad", sigma_yaw_rad, "loop-closure heading std dev", Range{1e-6, 10.0});
  }
  void validate() const;
};

// diag(1/σ_xy², 1/σ_xy², 1/σ_yaw²): the information of a closure over a full shared view.
Eigen::Matrix3d loopClosureInformation(const LoopClosureConfig& config);

// ω ∈ [0, 1]: the share of a's view sector (apex a.xy, centred on a.yaw_rad, angle fov_rad,
// radius range_m) that lies inside b's: area(S_a ∩ S_b) / area(S_a), occlusion ignored (the
// pose graph has no map). Integrated on a fixed area-weighted polar grid of S_a (32 × 16
// cells), so the error is below 1/32 for sectors that share their apex.
double viewOverlap(const Pose2& a, const Pose2& b, double range_m, double fov_rad);
double viewOverlap(const Pose2& a, const Pose2& b, const LoopClosureConfig& config);

struct AgentGraphConfig {
  double keyframe_distance_m = 0.5;
  double keyframe_angle_rad = 0.5;
  OdometryNoiseConfig odometry;
  LoopClosureConfig loop_closure;

  template <class V, class Range = config::Range>
  void declare(V& v) {
    v.field("keyframe_distance_m", keyframe_distance_m, "distance between keyframes",
            Range{1e-3, 100.0});
    v.field("keyframe_angle_rad", keyframe_angle_rad, "heading change between keyframes",
            Range{1e-3, 3.14159266});
    v.section("odometry", odometry);
    v.section("loop_closure", loop_closure);
  }
  void validate() const;  // throws PoseGraphError naming the key
};

// D-opt weight of an edge, γ = ‖Φ‖₀ = det(Φ)^{1/ℓ}. In SE(2) det Ad = 1, so the local and the
// world-frame (eq. 4.20) information give the same weight.
double dOptWeight(const Eigen::MatrixXd& information);

struct Keyframe {
  Pose2 pose;
  double travel_m = 0.0;  // path length fed up to this keyframe
};

class AgentGraph {
 public:
  explicit AgentGraph(const AgentGraphConfig& config = {});

  const AgentGraphConfig& config() const { return config_; }

  // Feeds the robot's (ground-truth) pose; returns the new keyframe's index if it made one.
  std::optional<std::size_t> addPose(const Pose2& pose);
  // Makes a keyframe at `pose` unconditionally (e.g. at a decision); returns its index.
  std::size_t addKeyframe(const Pose2& pose);

  std::size_t numKeyframes() const { return keyframes_.size(); }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const Keyframe& lastKeyframe() const;  // throws PoseGraphError when empty
  std::size_t numLoopClosures() const { return num_loop_closures_; }
  double travelM() const { return travel_m_; }  // path length fed so far

  // The pose graph (node i = keyframe i) and γ_j = ‖Φ_j‖₀ per edge, in edge order.
  const PoseGraph& poseGraph() const { return graph_; }
  const std::vector<double>& edgeWeights() const { return weights_; }

  // Older keyframes that a keyframe at `pose` with path length `travel_m` would close a loop
  // with (rule above), nearest first; at most loop_closure.max_per_keyframe.
  std::vector<std::size_t> loopClosureCandidates(const Pose2& pose, double travel_m) const;
  // True when two keyframes satisfy the loop-closure rule (distance, heading, overlap, travel).
  bool closesLoop(const Pose2& a, double travel_a_m, const Pose2& b, double travel_b_m) const;

 private:
  void track(const Pose2& pose);             // travel bookkeeping
  std::size_t makeKeyframe(const Pose2& pose);
  void connect(std::size_t from, std::size_t to, const Eigen::Matrix3d& information);
  long cellKey(const Eigen::Vector2d& xy, int dx, int dy) const;

  AgentGraphConfig config_;
  std::vector<Keyframe> keyframes_;
  PoseGraph graph_{PoseKind::kSE2};
  std::vector<double> weights_;
  std::size_t num_loop_closures_ = 0;
  std::optional<Pose2> last_pose_;
  double travel_m_ = 0.0;
  std::unordered_map<long, std::vector<std::size_t>> grid_;  // cell (radius_m) -> keyframes
};

}  // namespace dsgx::spectral
