#include "target_memory.h"

#include <algorithm>
#include <limits>

namespace dsgx::planner::detail {

dsg::NodeId TargetMemory::canonicalId(const ViewTarget& target) const {
  if (entries_.count(target.id)) return target.id;
  dsg::NodeId best = target.id;
  double best_d = std::numeric_limits<double>::infinity();
  const char prefix = dsg::NodeSymbol(target.id).prefix();  // the kind, with `object`
  for (const auto& [id, e] : entries_) {  // sorted ids: ties keep the lower one
    if (e.object != target.object || e.prefix != prefix) continue;
    const double d = (e.centre - target.centre).norm();
    const double reach = std::max(match_distance_m_, match_radius_fraction_ * std::min(e.radius_m, target.radius_m));
    if (d < reach && d < best_d) {
      best = id;
      best_d = d;
    }
  }
  return best;
}

void TargetMemory::remember(dsg::NodeId canonical, const ViewTarget& target) {
  entries_.try_emplace(canonical, Entry{target.centre, target.radius_m, target.object,
                                        dsg::NodeSymbol(canonical).prefix()});
}

}  // namespace dsgx::planner::detail
