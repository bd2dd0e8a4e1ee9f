#include "dsgx/spectral/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace dsgx::spectral {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Pose Pose::fromSE2(double x, double y, double theta_rad) {
  Pose p;
  p.t = Eigen::Vector3d(x, y, 0.0);
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ()));
  return p;
}

double Pose::yaw() const {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Pose Pose::inverse() const {
  Pose p;
  p.q = q.conjugate();
  p.t = -(p.q * t);
  return p;
}

Pose Pose::operator*(const Pose& other) const {
  Pose p;
  p.q = (q * other.q).normalized();
  p.t = t + q * other.t;
  return p;
}

bool Edge::isOdometry(const std::vector<Node>& nodes) const {
  return std::labs(nodes[from].id - nodes[to].id) == 1;
}

std::size_t PoseGraph::addNode(long id, const Pose& pose) {
  if (index_.count(id)) throw PoseGraphError("duplicate node id " + std::to_string(id));
  index_[id] = nodes_.size();
  nodes_.push_back({id, pose});
  return nodes_.size() - 1;
}

void PoseGraph::addEdge(const Edge& edge) {
  if (edge.from >= nodes_.size() || edge.to >= nodes_.size() || edge.from == edge.to)
    throw PoseGraphError("edge between invalid node indices " + std::to_string(edge.from) +
                         " and " + std::to_string(edge.to));
  if (edge.information.rows() != dof() || edge.information.cols() != dof())
    throw PoseGraphError("edge information has the wrong size");
  edges_.push_back(edge);
}

std::size_t PoseGraph::indexOf(long id) const {
  auto it = index_.find(id);
  if (it == index_.end()) throw PoseGraphError("unknown node id " + std::to_string(id));
  return it->second;
}

std::vector<std::size_t> PoseGraph::components() const {
  // Union-find over the edges, then components renumbered by their first node.
  std::vector<std::size_t> parent(nodes_.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto root = [&parent](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Edge& e : edges_) parent[root(e.from)] = root(e.to);
  std::vector<std::size_t> label(nodes_.size()), number(nodes_.size(), nodes_.size());
  std::size_t next = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    std::size_t& n = number[root(i)];
    if (n == nodes_.size()) n = next++;
    label[i] = n;
  }
  return label;
}

PoseGraph PoseGraph::prefix(std::size_t n) const {
  PoseGraph g(kind_);
  n = std::min(n, nodes_.size());
  for (std::size_t i = 0; i < n; ++i) g.addNode(nodes_[i].id, nodes_[i].pose);
  for (const Edge& e : edges_)
    if (e.from < n && e.to < n) g.edges_.push_back(e);
  return g;
}

Eigen::MatrixXd adjointOfInverse(const Pose& pose, PoseKind kind) {
  const Pose inv = pose.inverse();
  if (kind == PoseKind::kSE2) {
    // Ad_T = [R, (t_y, −t_x)ᵀ; 0, 1] for T = (R, t) acting on [v; ω].
    const double c = std::cos(inv.yaw()), s = std::sin(inv.yaw());
    Eigen::MatrixXd ad(3, 3);
    ad << c, -s, inv.t.y(), s, c, -inv.t.x(), 0, 0, 1;
    return ad;
  }
  // Ad_T = [R, [t]× R; 0, R] for T = (R, t) acting on [ρ; θ].
  const Eigen::Matrix3d r = inv.q.toRotationMatrix();
  Eigen::MatrixXd ad = Eigen::MatrixXd::Zero(6, 6);
  ad.topLeftCorner<3, 3>() = r;
  ad.topRightCorner<3, 3>() = skew(inv.t) * r;
  ad.bottomRightCorner<3, 3>() = r;
  return ad;
}

Eigen::MatrixXd worldInformation(const PoseGraph& graph, const Edge& edge) {
  const Eigen::MatrixXd ad = adjointOfInverse(graph.nodes()[edge.from].pose, graph.kind());
  Eigen::MatrixXd phi = ad.transpose() * edge.information * ad;
  return 0.5 * (phi + phi.transpose());
}

std::vector<Eigen::MatrixXd> worldInformations(const PoseGraph& graph) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(graph.numEdges());
  for (const Edge& e : graph.edges()) out.push_back(worldInformation(graph, e));
  return out;
}

}  // namespace dsgx::spectral
