// Nearest / containing place and segment clearance over the ESDF.
#include "dsgx/places/place_queries.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::places {

namespace {

struct Best {
  std::optional<dsg::NodeId> id;
  double distance_m = std::numeric_limits<double>::infinity();
  void offer(dsg::NodeId candidate, double d) {
    if (d < distance_m) {  // places come in increasing id order: ties keep the smaller id
      distance_m = d;
      id = candidate;
    }
  }
};

// Nearest place centre overall and nearest among the spheres containing p.
void scan(const dsg::SceneGraph& graph, const Eigen::Vector3d& p, Best& containing, Best& nearest) {
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto* attrs = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (!attrs) continue;
    const double d = (attrs->position - p).norm();
    nearest.offer(id, d);
    if (d <= attrs->distance) containing.offer(id, d);
  }
}

}  // namespace

std::optional<dsg::NodeId> placeContaining(const dsg::SceneGraph& graph, const Eigen::Vector3d& p) {
  Best containing, nearest;
  scan(graph, p, containing, nearest);
  return containing.id;
}

std::optional<dsg::NodeId> findNearestPlace(const dsg::SceneGraph& graph, const Eigen::Vector3d& p) {
  Best containing, nearest;
  scan(graph, p, containing, nearest);
  return containing.id ? containing.id : nearest.id;
}

std::optional<double> segmentClearance(const Layer<EsdfVoxel>& esdf, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b) {
  const GridGeometry& geo = esdf.geometry();
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * geo.voxel_size_m))));
  double clearance = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(i) / steps);
    const EsdfVoxel* v = esdf.findVoxel(geo.globalIndexOf(q));
    if (!v || !v->observed || v->fixed || v->inside) return std::nullopt;
    clearance = std::min(clearance, static_cast<double>(v->distance_m));
  }
  return clearance;
}

}  // namespace dsgx::places
