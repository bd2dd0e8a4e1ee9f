#pragma once
// A layered 3D scene graph (DSG) in Spark-DSG's model: nodes live in layers (LayerKey), edges
// join nodes of the same layer (siblings) or of different layers. An edge between layers of
// different ids is a parent/child edge, the node of the higher layer being the parent.
//
// dsgx's rule (stricter than Spark-DSG's default, equal to its `enforce_parent_constraints`):
// a node has at most one parent. addEdge rejects a second parent unless asked to replace the
// old one. Iteration is deterministic: nodes and edges in sorted id order.
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsgx/dsg/attributes.h"
#include "dsgx/dsg/dsg_mesh.h"
#include "dsgx/dsg/layer.h"
#include "dsgx/dsg/node_symbol.h"

namespace dsgx::dsg {

// An undirected edge's key: the two ids in increasing order (Spark-DSG's EdgeKey).
struct EdgeKey {
  NodeId lo = 0;
  NodeId hi = 0;
  EdgeKey() = default;
  EdgeKey(NodeId a, NodeId b) : lo(a < b ? a : b), hi(a < b ? b : a) {}
  auto operator<=>(const EdgeKey&) const = default;
};

class Node {
 public:
  // Nodes are made by SceneGraph::addNode; a free-standing Node is of no use.
  Node(NodeId id, LayerKey layer, NodeAttributesPtr attributes)
      : id_(id), layer_(layer), attributes_(std::move(attributes)) {}

  NodeId id() const { return id_; }
  NodeSymbol symbol() const { return NodeSymbol(id_); }
  const LayerKey& layer() const { return layer_; }
  const NodeAttributes& attributes() const { return *attributes_; }
  NodeAttributes& attributes() { return *attributes_; }
  // The attributes as `T`, or nullptr when they are of another type.
  template <typename T>
  const T* as() const { return attributesAs<T>(*attributes_); }
  template <typename T>
  T* as() { return attributesAs<T>(*attributes_); }
  std::optional<NodeId> parent() const { return parent_; }
  // Every node sharing an edge with this one (any layer), sorted.
  const std::set<NodeId>& adjacent() const { return adjacent_; }

 private:
  friend class SceneGraph;

  NodeId id_;
  LayerKey layer_;
  NodeAttributesPtr attributes_;
  std::optional<NodeId> parent_;
  std::set<NodeId> adjacent_;  // every node sharing an edge with this one
};

// As stored: source/target keep the direction the edge was added with (files keep it too).
struct Edge {
  NodeId source = 0;
  NodeId target = 0;
  EdgeAttributes attributes;
};

// What addEdge does when the child already has a (different) parent.
enum class ParentPolicy {
  kReject,   // throw InputError naming the child and both parents
  kReplace,  // remove the old parent edge first (Spark-DSG's enforce_parent_constraints)
};

class SceneGraph {
 public:
  // Spark-DSG's default layout (defaultLayerKeys / defaultLayerNames).
  SceneGraph();
  SceneGraph(std::vector<LayerKey> layer_keys, std::map<std::string, LayerKey> layer_names);

  SceneGraph(const SceneGraph& other);
  SceneGraph& operator=(const SceneGraph& other);
  SceneGraph(SceneGraph&&) noexcept = default;
  SceneGraph& operator=(SceneGraph&&) noexcept = default;
  ~SceneGraph() = default;

  // Layers --------------------------------------------------------------------------------
  const std::set<LayerKey>& layerKeys() const { return layer_keys_; }
  const std::map<std::string, LayerKey>& layerNames() const { return layer_names_; }
  // True when some declared key has this layer id (nodes may use any partition of it).
  bool hasLayer(LayerId layer) const;
  std::optional<LayerKey> layerByName(const std::string& name) const;

  // Nodes ---------------------------------------------------------------------------------
  // Throws InputError when the id exists already, the layer is not declared or attrs is null.
  Node& addNode(LayerKey layer, NodeId id, NodeAttributesPtr attrs);
  template <typename T>
  Node& addNode(LayerKey layer, NodeId id, T attrs) {
    return addNode(layer, id, NodeAttributesPtr(std::make_unique<T>(std::move(attrs))));
  }
  // Removes the node and every edge touching it; false when there is no such node.
  bool removeNode(NodeId id);
  bool hasNode(NodeId id) const { return nodes_.count(id) != 0; }
  const Node* findNode(NodeId id) const;
  Node* findNode(NodeId id);
  // Throws NotFoundError naming the symbol.
  const Node& getNode(NodeId id) const;
  Node& getNode(NodeId id);

  // Every node, sorted by id.
  const std::map<NodeId, Node>& nodes() const { return nodes_; }
  // Ids of the nodes of one layer key, sorted.
  std::vector<NodeId> nodeIds(const LayerKey& layer) const;
  // Keys that hold at least one node, sorted (partitions included).
  std::vector<LayerKey> occupiedLayers() const;
  std::size_t numNodes() const { return nodes_.size(); }
  std::size_t numNodes(const LayerKey& layer) const;

  // Edges ---------------------------------------------------------------------------------
  // Adds an undirected edge. Returns false (and changes nothing) when it exists already.
  // Throws NotFoundError when an end is missing, InputError on a self-loop or (kReject) when
  // the edge would give a node a second parent.
  bool addEdge(NodeId source, NodeId target, EdgeAttributes attrs = {},
               ParentPolicy policy = ParentPolicy::kReject);
  bool removeEdge(NodeId a, NodeId b);
  bool hasEdge(NodeId a, NodeId b) const { return edges_.count(EdgeKey(a, b)) != 0; }
  const Edge* findEdge(NodeId a, NodeId b) const;
  // Throws NotFoundError naming both symbols.
  const Edge& getEdge(NodeId a, NodeId b) const;

  // Every edge, sorted by key.
  const std::map<EdgeKey, Edge>& edges() const { return edges_; }
  // Edges between nodes of the same layer key, sorted.
  std::vector<EdgeKey> intraLayerEdges(const LayerKey& layer) const;
  // Edges between nodes of different layer keys, sorted.
  const std::set<EdgeKey>& interLayerEdges() const { return interlayer_edges_; }
  std::size_t numEdges() const { return edges_.size(); }

  // Relations (throw NotFoundError for a missing node) ------------------------------------
  // Nodes joined to `id` by an edge within its layer key, sorted.
  std::vector<NodeId> neighbours(NodeId id) const;
  std::optional<NodeId> parent(NodeId id) const { return getNode(id).parent_; }
  // Nodes of lower layers joined to `id`, sorted.
  std::vector<NodeId> children(NodeId id) const;

  // Graph-level data ----------------------------------------------------------------------
  // The file's top-level "metadata" object (dsgx keeps its own under "dsgx").
  nlohmann::json& metadata() { return metadata_; }
  const nlohmann::json& metadata() const { return metadata_; }
  const std::optional<DsgMesh>& mesh() const { return mesh_; }
  void setMesh(DsgMesh mesh) { mesh_ = std::move(mesh); }
  void clearMesh() { mesh_.reset(); }

 private:
  void linkParent(Node& parent, Node& child, ParentPolicy policy);

  std::set<LayerKey> layer_keys_;
  std::map<std::string, LayerKey> layer_names_;
  std::map<NodeId, Node> nodes_;
  std::map<LayerKey, std::set<NodeId>> layer_nodes_;
  std::map<EdgeKey, Edge> edges_;
  std::map<LayerKey, std::set<EdgeKey>> layer_edges_;
  std::set<EdgeKey> interlayer_edges_;
  nlohmann::json metadata_ = nlohmann::json::object();
  std::optional<DsgMesh> mesh_;
};

}  // namespace dsgx::dsg
