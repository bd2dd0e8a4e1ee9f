#pragma once
// SE(2)/SE(3) pose graphs: nodes with absolute poses, edges with a relative pose and its
// information matrix. This library is deliberately independent of dsgx::core (it links only
// Eigen, CHOLMOD and Ceres); input problems are reported as PoseGraphError.
//
// Tangent conventions (ℓ = 3 in SE(2), 6 in SE(3)):
//   SE(2): [x, y, θ]            (m, m, rad)
//   SE(3): [x, y, z, θx, θy, θz] (m, rad; θ is a rotation vector)
// Edge information matrices are stored in these coordinates. g2o's EDGE_SE3:QUAT stores the
// information of the quaternion's vector part (≈ θ/2); the reader converts it with
// Ω_θ = Jᵀ Ω_q J, J = ∂q_vec/∂θ ≈ I/2, i.e. rotation rows and columns are scaled by 1/2
// (the rotation block by 1/4), and the writer undoes it.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dsgx::spectral {

// Bad pose-graph input (file, line, value) or an unusable graph.
class PoseGraphError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PoseKind { kSE2, kSE3 };

// Rigid transform. In SE(2) t.z() == 0 and q is a rotation about z.
struct Pose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  static Pose fromSE2(double x, double y, double theta_rad);
  double yaw() const;  // rad, the SE(2) heading
  Pose inverse() const;
  Pose operator*(const Pose& other) const;
};

struct Node {
  long id = 0;  // id as written in the file
  Pose pose;    // T_wi
};

struct Edge {
  std::size_t from = 0;     // node index i (T_ik = T_wi⁻¹ T_wk)
  std::size_t to = 0;       // node index k
  Pose relative;            // measured T_ik
  Eigen::MatrixXd information;  // ℓ×ℓ, symmetric positive definite, tangent coordinates above
  bool isOdometry(const std::vector<Node>& nodes) const;  // |id_i − id_k| == 1
};

class PoseGraph {
 public:
  explicit PoseGraph(PoseKind kind = PoseKind::kSE2) : kind_(kind) {}

  PoseKind kind() const { return kind_; }
  int dof() const { return kind_ == PoseKind::kSE2 ? 3 : 6; }  // ℓ
  std::size_t numNodes() const { return nodes_.size(); }
  std::size_t numEdges() const { return edges_.size(); }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  std::vector<Node>& mutableNodes() { return nodes_; }

  // Appends a node; returns its index. Ids must be unique (throws PoseGraphError).
  std::size_t addNode(long id, const Pose& pose);
  // Adds an edge between node indices; information must be dof()×dof().
  void addEdge(const Edge& edge);
  // Index of the node with `id`; throws PoseGraphError if absent.
  std::size_t indexOf(long id) const;

  // The sub-graph of the first `n` nodes (by index) and every edge among them.
  PoseGraph prefix(std::size_t n) const;

  // Connected component of every node (by index; components numbered 0, 1, ... in order of
  // their first node). A graph whose FIM or reduced Laplacian is evaluated must have one.
  std::vector<std::size_t> components() const;

 private:
  PoseKind kind_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::unordered_map<long, std::size_t> index_;
};

// Adjoint of T⁻¹ (ℓ×ℓ) in the tangent order above: maps a world-frame perturbation of T to the
// frame of T.
Eigen::MatrixXd adjointOfInverse(const Pose& pose, PoseKind kind);

// Φ_j in the world frame (thesis eq. 4.20): Ad_{T_wi⁻¹}ᵀ Φ̃_j Ad_{T_wi⁻¹}, T_wi the pose of the
// edge's first node at the graph's current estimate.
Eigen::MatrixXd worldInformation(const PoseGraph& graph, const Edge& edge);

// The world-frame information of every edge, in edge order.
std::vector<Eigen::MatrixXd> worldInformations(const PoseGraph& graph);

}  // namespace dsgx::spectral
