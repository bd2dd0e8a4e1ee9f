#include "room_progress.h"

namespace dsgx::planner::detail {

void RoomProgress::charge(dsg::NodeId room, double utility, double elapsed_s) {
  Record& r = rooms_[room];
  if (r.stalled) return;
  if (!r.started) {
    // The reference is the utility at the end of the first goal in the room.
    r = Record{utility, 0.0, true, false, 0.0};
    return;
  }
  r.charged_s += elapsed_s;
  if (r.charged_s < rule_.window_s) return;
  if (r.reference_utility - utility < rule_.min_drop_fraction * r.reference_utility) {
    r.stalled = true;
    r.stalled_utility = utility;
    return;
  }
  r.reference_utility = utility;
  r.charged_s = 0.0;
}

bool RoomProgress::stalled(dsg::NodeId room, double utility) {
  const auto it = rooms_.find(room);
  if (it == rooms_.end() || !it->second.stalled) return false;
  if (utility > (1.0 + rule_.regrow_fraction) * it->second.stalled_utility) {
    rooms_.erase(it);
    return false;
  }
  return true;
}

std::size_t RoomProgress::numStalled() const {
  std::size_t n = 0;
  for (const auto& [room, r] : rooms_) n += r.stalled ? 1 : 0;
  return n;
}

}  // namespace dsgx::planner::detail
