#include "dsgx/render/gl/view_scene.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"

namespace dsgx::render::gl {
namespace {

constexpr Rgb8 kUnlabelledColor{175, 175, 175};
constexpr Rgb8 kEdgeColor{90, 90, 90};
constexpr Rgb8 kAgentColor{30, 30, 30};
constexpr Rgb8 kBuildingColor{60, 60, 60};
constexpr Rgb8 kInterlayerColor{150, 150, 150};
constexpr Rgb8 kFrontierColor{255, 140, 0};  // frontier nodes (layer 3 partition 1): orange

// What the view draws a node as (by layer id, and for layer 2 by attribute type).
enum class Role { kObject, kAgent, kPlace, kRoom, kBuilding };

std::string symbolText(dsg::NodeId id) {
  std::ostringstream s;
  s << dsg::NodeSymbol(id);
  return s.str();
}

Role roleOf(const dsg::Node& n) {
  switch (n.layer().layer) {
    case dsg::LayerId::kObjects:  // == kAgents
      if (n.as<dsg::AgentNodeAttributes>() || dsg::layout::isAgent(n.id())) return Role::kAgent;
      return Role::kObject;
    case dsg::LayerId::kPlaces: return Role::kPlace;
    case dsg::LayerId::kRooms: return Role::kRoom;
    case dsg::LayerId::kBuildings: return Role::kBuilding;
    default: break;
  }
  throw InputError("node " + symbolText(n.id()) + ": layer " + dsg::layerName(n.layer()) +
                   " is not one dsgx view draws (objects/agents 2, places 3, rooms 4, building 5)");
}

Rgb8 classColorOf(const dsg::SemanticNodeAttributes& a) {
  if (auto c = mesh::findClass(a.name)) return mesh::classColor(*c);
  if (a.semantic_label < mesh::classCount())
    return mesh::classColor(mesh::ClassId{static_cast<std::uint16_t>(a.semantic_label)});
  return mesh::classColor(mesh::otherClass());
}

struct Context {
  const dsg::SceneGraph& graph;
  const ViewConfig& cfg;
  const LayerSet& layers;
  std::map<dsg::NodeId, Role> roles;
  std::map<dsg::NodeId, int> room_index;     // in sorted room-id order
  std::map<dsg::NodeId, Eigen::Vector3f> drawn;  // lifted position of every drawn node
  std::map<dsg::NodeId, Rgb8> colors;
};

double lift(const ViewConfig& c, Role r) {
  const auto& h = c.layer_height_m;
  switch (r) {
    case Role::kObject: return h.objects_m;
    case Role::kAgent: return h.agents_m;
    case Role::kPlace: return h.places_m;
    case Role::kRoom: return h.rooms_m;
    case Role::kBuilding: return h.building_m;
  }
  return 0.0;
}

bool shown(const LayerSet& s, Role r) {
  switch (r) {
    case Role::kObject: return s.objects;
    case Role::kAgent: return s.agents;
    case Role::kPlace: return s.places;
    case Role::kRoom: return s.rooms;
    case Role::kBuilding: return s.building;
  }
  return false;
}

Eigen::Vector3f lifted(const Context& ctx, const dsg::Node& n, Role r) {
  Eigen::Vector3d p = n.attributes().position;
  p.z() += lift(ctx.cfg, r);
  return p.cast<float>();
}

void addBoxEdges(ViewScene& out, const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                 const Eigen::Matrix3d& rot, double lift_m, Rgb8 color, float width_px) {
  Eigen::Vector3f c[8];
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    Eigen::Vector3d p = center + rot * s.cwiseProduct(half);
    p.z() += lift_m;
    c[k] = p.cast<float>();
  }
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
      if (!(a & bit)) out.lines.push_back({c[a], c[a | bit], color, width_px});
}

// The object's box: its bounding_box, else the metadata `aabb`; false when it has neither.
bool objectBox(const dsg::ObjectNodeAttributes& a, Eigen::Vector3d& center, Eigen::Vector3d& half,
               Eigen::Matrix3d& rot) {
  if (a.bounding_box.type != dsg::BoundingBox::Type::kInvalid) {
    center = a.bounding_box.center;
    half = 0.5 * a.bounding_box.dimensions;
    rot = a.bounding_box.rotation.normalized().toRotationMatrix();
    return true;
  }
  const auto it = a.metadata.find(dsg::layout::keys::kAabb);
  if (it == a.metadata.end() || !it->is_object() || !it->contains("min") || !it->contains("max"))
    return false;
  const auto& lo = (*it)["min"];
  const auto& hi = (*it)["max"];
  if (!lo.is_array() || !hi.is_array() || lo.size() != 3 || hi.size() != 3) return false;
  for (int k = 0; k < 3; ++k) {
    if (!lo[k].is_number() || !hi[k].is_number()) return false;
    center[k] = 0.5 * (lo[k].get<double>() + hi[k].get<double>());
    half[k] = 0.5 * (hi[k].get<double>() - lo[k].get<double>());
  }
  rot.setIdentity();
  return true;
}

void addObject(Context& ctx, ViewScene& out, const dsg::Node& n) {
  const auto* a = n.as<dsg::ObjectNodeAttributes>();
  const auto* s = n.as<dsg::SemanticNodeAttributes>();
  const Rgb8 color = s ? classColorOf(*s) : mesh::classColor(mesh::otherClass());
  const Eigen::Vector3f p = lifted(ctx, n, Role::kObject);
  out.spheres.push_back({p, static_cast<float>(ctx.cfg.object_radius_m), color});
  Eigen::Vector3d c, h;
  Eigen::Matrix3d r;
  if (a && objectBox(*a, c, h, r))
    addBoxEdges(out, c, h, r, ctx.cfg.layer_height_m.objects_m, color,
                static_cast<float>(ctx.cfg.box_edge_px));
  if (ctx.cfg.label_objects && s && !s->name.empty())
    out.labels.push_back({p, s->name, color, static_cast<float>(ctx.cfg.label_px * 0.3)});
  ctx.drawn[n.id()] = p;
  ctx.colors[n.id()] = color;
}

void addAgents(Context& ctx, ViewScene& out, const std::vector<const dsg::Node*>& agents) {
  std::vector<std::pair<std::int64_t, const dsg::Node*>> order;
  for (const dsg::Node* n : agents) {
    const auto* a = n->as<dsg::AgentNodeAttributes>();
    order.emplace_back(a ? a->timestamp_ns : 0, n);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  const Eigen::Vector3f* prev = nullptr;
  for (const auto& [t, n] : order) {
    const Eigen::Vector3f p = lifted(ctx, *n, Role::kAgent);
    out.spheres.push_back({p, static_cast<float>(ctx.cfg.keyframe_radius_m), kAgentColor});
    auto& stored = ctx.drawn[n->id()] = p;
    ctx.colors[n->id()] = kAgentColor;
    if (prev) out.lines.push_back({*prev, p, kAgentColor, static_cast<float>(ctx.cfg.trajectory_px)});
    prev = &stored;
  }
}

void addNode(Context& ctx, ViewScene& out, const dsg::Node& n, Role role) {
  const Eigen::Vector3f p = lifted(ctx, n, role);
  const auto* s = n.as<dsg::SemanticNodeAttributes>();
  if (role == Role::kPlace) {
    const auto parent = n.parent();
    const auto it = parent ? ctx.room_index.find(*parent) : ctx.room_index.end();
    const Rgb8 color = dsg::layout::isFrontier(n.id())
                           ? kFrontierColor
                           : roomColor(it == ctx.room_index.end() ? -1 : it->second);
    out.spheres.push_back({p, static_cast<float>(ctx.cfg.place_radius_m), color});
    ctx.colors[n.id()] = color;
  } else if (role == Role::kRoom) {
    const Rgb8 color = roomColor(ctx.room_index.at(n.id()));
    out.spheres.push_back({p, static_cast<float>(ctx.cfg.room_radius_m), color});
    const std::string text = s && !s->name.empty() ? s->name : symbolText(n.id());
    out.labels.push_back({p, text, color, static_cast<float>(ctx.cfg.label_px * 0.6)});
    ctx.colors[n.id()] = color;
  } else {  // building
    out.spheres.push_back({p, static_cast<float>(ctx.cfg.building_radius_m), kBuildingColor});
    const std::string text = s && !s->name.empty() ? s->name : "building " + symbolText(n.id());
    out.labels.push_back({p, text, kBuildingColor, static_cast<float>(ctx.cfg.label_px * 0.7)});
    ctx.colors[n.id()] = kBuildingColor;
  }
  ctx.drawn[n.id()] = p;
}

void addEdges(Context& ctx, ViewScene& out) {
  for (const auto& [key, edge] : ctx.graph.edges()) {
    const auto a = ctx.drawn.find(key.lo), b = ctx.drawn.find(key.hi);
    if (a == ctx.drawn.end() || b == ctx.drawn.end()) continue;
    const Role ra = ctx.roles.at(key.lo), rb = ctx.roles.at(key.hi);
    if (ra == rb) {
      if (ra == Role::kPlace) {
        const bool frontier = dsg::layout::isFrontier(key.lo) || dsg::layout::isFrontier(key.hi);
        out.lines.push_back({a->second, b->second, frontier ? kFrontierColor : kEdgeColor,
                             static_cast<float>(ctx.cfg.place_edge_px)});
      }
      else if (ra == Role::kRoom)
        out.lines.push_back({a->second, b->second, kEdgeColor, static_cast<float>(ctx.cfg.room_edge_px)});
      continue;  // agent odometry is drawn as the trajectory; others have no sibling edges
    }
    if (ra == Role::kObject || rb == Role::kObject || ra == Role::kAgent || rb == Role::kAgent) {
      if ((ra == Role::kObject || ra == Role::kAgent) && (rb == Role::kObject || rb == Role::kAgent))
        continue;  // same layer 2, not a parent edge
    }
    // Child -> parent: the line takes the parent's colour (a room's, for its places).
    const bool lo_is_parent = ctx.graph.getNode(key.lo).layer().isParentOf(ctx.graph.getNode(key.hi).layer());
    const dsg::NodeId parent = lo_is_parent ? key.lo : key.hi;
    const Role rp = ctx.roles.at(parent);
    const Rgb8 color = rp == Role::kRoom ? ctx.colors.at(parent) : kInterlayerColor;
    out.lines.push_back({a->second, b->second, color, static_cast<float>(ctx.cfg.interlayer_edge_px)});
  }
}

Eigen::Vector3f faceNormal(const std::vector<Eigen::Vector3f>& v, const std::array<std::uint32_t, 3>& f) {
  return (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]);  // length = twice the area
}

void addMesh(const ViewMesh& m, const ViewConfig& cfg, ViewTriangles& out) {
  std::set<std::uint16_t> hidden;
  for (const auto& name : cfg.mesh_hidden_classes) {
    const auto c = mesh::findClass(name);
    if (!c) throw InputError("config key 'view.mesh_hidden_classes': '" + name + "' is not a class");
    hidden.insert(c->value);
  }
  const std::size_t nv = m.vertices.size();
  const bool labelled = m.classes.size() == nv;
  const float lift_m = static_cast<float>(cfg.layer_height_m.mesh_m);
  const float cut = static_cast<float>(cfg.mesh_cut_height_m);
  std::vector<std::int64_t> remap(nv, -1);
  for (std::size_t fi = 0; fi < m.faces.size(); ++fi) {
    const auto& f = m.faces[fi];
    bool keep = true;
    for (std::uint32_t i : f) {
      if (i >= nv)
        throw InputError("mesh face " + std::to_string(fi) + " refers to vertex " + std::to_string(i) +
                         " of " + std::to_string(nv));
      if ((labelled && hidden.count(m.classes[i])) || m.vertices[i].z() > cut) keep = false;
    }
    if (!keep) continue;
    for (std::uint32_t i : f) {
      if (remap[i] < 0) {
        remap[i] = static_cast<std::int64_t>(out.positions.size());
        out.positions.push_back(m.vertices[i] + Eigen::Vector3f(0, 0, lift_m));
        out.normals.push_back(Eigen::Vector3f::Zero());
        const std::uint16_t c = labelled ? m.classes[i] : ViewMesh::kUnlabelled;
        out.colors.push_back(c < mesh::classCount() ? mesh::classColor(mesh::ClassId{c}) : kUnlabelledColor);
      }
      out.indices.push_back(static_cast<std::uint32_t>(remap[i]));
    }
    const Eigen::Vector3f n = faceNormal(m.vertices, f);
    for (int k = 0; k < 3; ++k) out.normals[remap[f[k]]] += n;
  }
  for (auto& n : out.normals) {
    const float len = n.norm();
    n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

}  // namespace

LayerSet LayerSet::parse(const std::string& list) {
  if (list == "all") return LayerSet{};
  LayerSet s{false, false, false, false, false, false};
  std::stringstream ss(list);
  std::string name;
  bool any = false;
  while (std::getline(ss, name, ',')) {
    if (name == "mesh") s.mesh = true;
    else if (name == "objects") s.objects = true;
    else if (name == "places") s.places = true;
    else if (name == "rooms") s.rooms = true;
    else if (name == "building") s.building = true;
    else if (name == "agents") s.agents = true;
    else
      throw InputError("--layers '" + list + "': unknown layer '" + name +
                       "' (mesh, objects, places, rooms, building, agents, or all)");
    any = true;
  }
  if (!any) throw InputError("--layers: empty list");
  return s;
}

Eigen::AlignedBox3d ViewScene::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& p : mesh.positions) b.extend(p.cast<double>());
  for (const auto& s : spheres) {
    b.extend((s.center.array() - s.radius_m).matrix().cast<double>());
    b.extend((s.center.array() + s.radius_m).matrix().cast<double>());
  }
  for (const auto& l : lines) {
    b.extend(l.a.cast<double>());
    b.extend(l.b.cast<double>());
  }
  for (const auto& l : labels) b.extend(l.anchor.cast<double>());
  return b;
}

std::vector<Eigen::Vector3d> ViewScene::framingPoints(std::size_t max_mesh_points) const {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = mesh.positions.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + max_mesh_points - 1) / std::max<std::size_t>(max_mesh_points, 1));
  for (std::size_t i = 0; i < n; i += stride) out.push_back(mesh.positions[i].cast<double>());
  for (const auto& s : spheres)
    for (int k = 0; k < 3; ++k)
      for (const double sign : {-1.0, 1.0}) {
        Eigen::Vector3d p = s.center.cast<double>();
        p[k] += sign * s.radius_m;
        out.push_back(p);
      }
  for (const auto& l : lines) {
    out.push_back(l.a.cast<double>());
    out.push_back(l.b.cast<double>());
  }
  for (const auto& l : labels) out.push_back(l.anchor.cast<double>());
  return out;
}

ViewScene buildViewScene(const dsg::SceneGraph& graph, const ViewMesh* mesh,
                         const ViewConfig& config, const LayerSet& layers) {
  ViewScene out;
  Context ctx{graph, config, layers, {}, {}, {}, {}};
  for (const auto& [id, node] : graph.nodes()) ctx.roles[id] = roleOf(node);
  for (const auto& [id, role] : ctx.roles)
    if (role == Role::kRoom) ctx.room_index.emplace(id, static_cast<int>(ctx.room_index.size()));
  if (mesh && layers.mesh) addMesh(*mesh, config, out.mesh);
  std::vector<const dsg::Node*> agents;
  for (const auto& [id, node] : graph.nodes()) {
    const Role role = ctx.roles.at(id);
    if (!shown(layers, role)) continue;
    if (role == Role::kObject) addObject(ctx, out, node);
    else if (role == Role::kAgent) agents.push_back(&node);
    else addNode(ctx, out, node, role);
  }
  addAgents(ctx, out, agents);
  addEdges(ctx, out);
  return out;
}

}  // namespace dsgx::render::gl
