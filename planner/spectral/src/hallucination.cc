#include "dsgx/spectral/hallucination.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace dsgx::spectral {
namespace {

// Crossings this close past a segment's end (in its parameter) are placed at the end, so a
// threshold reached exactly at a waypoint is not lost to rounding.
constexpr double kEndSlack = 1e-9;

struct PathKeyframe {
  Pose2 pose;
  double along_m = 0.0;  // path length from path[0]
};

Pose2 interpolate(const Pose2& a, const Pose2& b, double t) {
  return {a.xy + t * (b.xy - a.xy), wrapAngle(a.yaw_rad + t * wrapAngle(b.yaw_rad - a.yaw_rad))};
}

bool reached(const Pose2& pose, const Pose2& key, double distance_m, double angle_rad) {
  return (pose.xy - key.xy).norm() >= distance_m ||
         std::abs(wrapAngle(pose.yaw_rad - key.yaw_rad)) >= angle_rad;
}

// Smallest t in (t0, 1] at which the segment a→b reaches the distance or angle threshold from
// `key`, or +∞. Requires the threshold not reached at t0.
double nextCrossing(const Pose2& a, const Pose2& b, const Pose2& key, double t0, double d,
                    double angle) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d dir = b.xy - a.xy, off = a.xy - key.xy;
  const double qa = dir.squaredNorm();
  if (qa > 0.0) {  // |off + t dir|² = d²: the larger root (the smaller lies before t0)
    const double qb = 2.0 * off.dot(dir), qc = off.squaredNorm() - d * d;
    const double disc = std::max(0.0, qb * qb - 4.0 * qa * qc);
    const double t = (-qb + std::sqrt(disc)) / (2.0 * qa);
    if (t > t0) best = std::min(best, t);
  }
  const double turn = wrapAngle(b.yaw_rad - a.yaw_rad);
  if (turn != 0.0) {  // δ(t) = δ(a) + t·turn reaches ±angle
    const double delta_a = wrapAngle(a.yaw_rad - key.yaw_rad);
    const double t = ((turn > 0.0 ? angle : -angle) - delta_a) / turn;
    if (t > t0) best = std::min(best, t);
  }
  return best;
}

std::vector<PathKeyframe> walkPath(const Pose2& last_keyframe, const std::vector<Pose2>& path,
                                   double d, double angle) {
  std::vector<PathKeyframe> out;
  if (path.empty()) return out;
  Pose2 key = last_keyframe;
  double along = 0.0;
  if (reached(path.front(), key, d, angle)) {
    out.push_back({path.front(), 0.0});
    key = path.front();
  }
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const Pose2 &a = path[s], &b = path[s + 1];
    const double length = (b.xy - a.xy).norm();
    double t0 = 0.0;
    for (;;) {
      double t = nextCrossing(a, b, key, t0, d, angle);
      if (!(t <= 1.0 + kEndSlack)) break;
      t = std::min(t, 1.0);  // a crossing at the segment's end, up to rounding
      key = interpolate(a, b, t);
      out.push_back({key, along + t * length});
      t0 = t;
    }
    along += length;
  }
  const Pose2& end = path.back();
  const bool at_key = (end.xy - key.xy).norm() < 1e-9 &&
                      std::abs(wrapAngle(end.yaw_rad - key.yaw_rad)) < 1e-9;
  if (!at_key) out.push_back({end, along});
  return out;
}

}  // namespace

void HallucinationConfig::validate() const { validateFields(*this, "hallucination"); }

std::size_t Branch::numLoopClosures() const {
  return static_cast<std::size_t>(
      std::count_if(edges.begin(), edges.end(), [](const BranchEdge& e) { return e.loop_closure; }));
}

PoseGraph Branch::materialize(const AgentGraph& graph) const {
  PoseGraph g = graph.poseGraph();
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const Pose2& p = keyframes[i];
    g.addNode(static_cast<long>(base_nodes + i), Pose::fromSE2(p.xy.x(), p.xy.y(), p.yaw_rad));
  }
  for (const BranchEdge& be : edges) {
    Edge e;
    e.from = be.from;
    e.to = be.to;
    e.relative = g.nodes()[be.from].pose.inverse() * g.nodes()[be.to].pose;
    e.information = be.information;
    g.addEdge(e);
  }
  return g;
}

std::vector<Pose2> keyframesAlongPath(const Pose2& last_keyframe, const std::vector<Pose2>& path,
                                      double keyframe_distance_m, double keyframe_angle_rad) {
  if (!(keyframe_distance_m > 0.0) || !(keyframe_angle_rad > 0.0))
    throw PoseGraphError("keyframe thresholds must be positive");
  std::vector<Pose2> out;
  for (const PathKeyframe& k :
       walkPath(last_keyframe, path, keyframe_distance_m, keyframe_angle_rad))
    out.push_back(k.pose);
  return out;
}

std::vector<Pose2> posesAlongPolyline(const std::vector<Eigen::Vector2d>& waypoints,
                                      double start_yaw_rad) {
  std::vector<Pose2> out;
  if (waypoints.empty()) return out;
  out.push_back({waypoints.front(), start_yaw_rad});
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d step = waypoints[i + 1] - waypoints[i];
    if (step.norm() < 1e-12) continue;
    const double yaw = std::atan2(step.y(), step.x());
    if (std::abs(wrapAngle(yaw - out.back().yaw_rad)) > 0.0) out.push_back({waypoints[i], yaw});
    out.push_back({waypoints[i + 1], yaw});
  }
  return out;
}

Branch hallucinate(const AgentGraph& graph, const std::vector<Pose2>& path,
                   const HallucinationConfig& config, const NoveltyFunction& novelty,
                   const LoopProbabilityFunction& probability,
                   const MarginalInformationFunction& marginal) {
  config.validate();
  const AgentGraphConfig& ag = graph.config();
  const Keyframe& last = graph.lastKeyframe();
  Branch branch;
  branch.base_nodes = graph.numKeyframes();
  const std::vector<PathKeyframe> predicted =
      walkPath(last.pose, path, ag.keyframe_distance_m, ag.keyframe_angle_rad);
  const Eigen::Matrix3d lc_info = loopClosureInformation(ag.loop_closure);
  const double lc_weight = dOptWeight(lc_info);
  const bool eq_5_3 = config.information_difference && static_cast<bool>(marginal);
  const std::size_t last_index = branch.base_nodes - 1;
  const double j_last = eq_5_3 ? marginal(last_index) : 0.0;
  const double total_nodes = static_cast<double>(branch.base_nodes + predicted.size());
  std::vector<double> travel;  // per predicted node
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const Pose2& p = predicted[i].pose;
    const std::size_t index = branch.base_nodes + i;
    const double sigma = std::clamp(novelty ? novelty(p) : 0.0, 0.0, config.max_novelty);
    const double travel_p = graph.travelM() + predicted[i].along_m;
    // Odometry from the previous node (the graph's last keyframe for the first one).
    const Pose2& prev = i == 0 ? last.pose : branch.keyframes.back();
    BranchEdge odo;
    odo.from = index - 1;
    odo.to = index;
    const Eigen::Matrix3d info = odometryInformation(
        ag.odometry, (p.xy - prev.xy).norm(), wrapAngle(p.yaw_rad - prev.yaw_rad));
    odo.information = (1.0 + sigma) * info;
    odo.weight = (1.0 + sigma) * dOptWeight(info);
    // Loop closures with existing keyframes and earlier predicted nodes, nearest first.
    std::vector<std::tuple<double, std::size_t, Pose2>> found;
    for (std::size_t c : graph.loopClosureCandidates(p, travel_p))
      found.emplace_back((graph.keyframes()[c].pose.xy - p.xy).norm(), c,
                         graph.keyframes()[c].pose);
    for (std::size_t j = 0; j < i; ++j) {
      const Pose2& q = branch.keyframes[j];
      if (graph.closesLoop(p, travel_p, q, travel[j]))
        found.emplace_back((q.xy - p.xy).norm(), branch.base_nodes + j, q);
    }
    std::sort(found.begin(), found.end(),
              [](const auto& x, const auto& y) {
                return std::tie(std::get<0>(x), std::get<1>(x)) <
                       std::tie(std::get<0>(y), std::get<1>(y));
              });
    branch.keyframes.push_back(p);
    branch.novelty.push_back(sigma);
    travel.push_back(travel_p);
    branch.edges.push_back(odo);
    int added = 0;
    for (const auto& [dist, c, pose_c] : found) {
      if (added >= ag.loop_closure.max_per_keyframe) break;
      const double p_lc =
          std::clamp(probability ? probability(p, pose_c) : config.loop_closure_probability, 0.0,
                     1.0);
      ++added;
      if (p_lc <= 0.0) continue;
      BranchEdge lc;
      lc.from = c;
      lc.to = index;
      double weight = 0.0;
      if (eq_5_3 && c < branch.base_nodes) {
        const double delta_phi = std::abs(j_last - marginal(c));
        const double psi = static_cast<double>(index - c + 1) / total_nodes;
        weight = (1.0 + sigma) * p_lc * psi * delta_phi;
      } else {
        weight = (1.0 + sigma) * p_lc * viewOverlap(p, pose_c, ag.loop_closure) * lc_weight;
      }
      if (!(weight > 0.0)) continue;
      lc.information = (weight / lc_weight) * lc_info;
      lc.weight = weight;
      lc.loop_closure = true;
      branch.edges.push_back(lc);
    }
  }
  return branch;
}

}  // namespace dsgx::spectral
