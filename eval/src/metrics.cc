#include "dsgx/eval/metrics.h"

namespace dsgx::eval {

nlohmann::json DsgMetrics::toJson() const {
  const RoomMetrics& r = rooms;
  const PlaceMetrics& p = places;
  const ObjectMetrics& o = objects;
  return {
      {"rooms",
       {{"precision", r.precision}, {"coverage", r.coverage}, {"recall", r.recall},
        {"connectivity_precision", r.connectivity_precision},
        {"connectivity_recall", r.connectivity_recall}, {"label_accuracy", r.label_accuracy},
        {"count", r.count}, {"gt_count", r.gt_count}, {"explored_gt_count", r.explored_gt_count},
        {"matched", r.matched}, {"in_uncounted", r.in_uncounted}, {"edges", r.edges}, {"gt_edges", r.gt_edges}}},
      {"places",
       {{"count", p.count}, {"edges", p.edges}, {"avg_degree", p.avg_degree},
        {"disconnected_fraction", p.disconnected_fraction}, {"clusters_gt5", p.clusters_gt5},
        {"components", p.components}, {"outside_fraction", p.outside_fraction},
        {"path_pairs", p.path_pairs}, {"paths_found", p.paths_found},
        {"mean_shortest_path_m", p.mean_shortest_path_m}}},
      {"objects",
       {{"count", o.count}, {"gt_count", o.gt_count}, {"explored_gt_count", o.explored_gt_count},
        {"matched", o.matched}, {"precision", o.precision}, {"coverage", o.coverage},
        {"recall", o.recall}, {"mean_error_m", o.mean_error_m}, {"max_error_m", o.max_error_m}}},
  };
}

DsgMetrics evaluateDsg(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                       const ObservedFloor& observed, const EvalConfig& cfg, core::Timings* timings) {
  config::validateConfig(cfg, "eval");
  DsgMetrics m;
  {
    core::ScopedTimer t(timings, "eval/rooms");
    m.rooms = evaluateRooms(graph, gt, observed, cfg);
  }
  {
    core::ScopedTimer t(timings, "eval/places");
    m.places = evaluatePlaces(graph, gt, cfg);
  }
  {
    core::ScopedTimer t(timings, "eval/objects");
    m.objects = evaluateObjects(graph, gt, observed, cfg);
  }
  return m;
}

}  // namespace dsgx::eval
