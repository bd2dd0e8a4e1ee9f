#pragma once
// Which rooms stopped paying for the time spent in them. Private to planner/src.
//
// Why: a room's utility (eq. 7.30, aggregated over its places and objects) keeps a residue
// that no reachable viewpoint removes (voxels above the driving pitch, inside furniture gaps,
// behind glass), and the residue grows with the room. On office_600 (quick profile, 1800 s,
// seed 0, main at aaa32a9) the merged corridor room held 25-31 k nats over ~1000 candidates
// above ε from 900 s to the end; myopic choice took it in 127 of the 130 decisions since while
// its utility did not fall (30.1 k at 1089 s, 27.8 k at 1486 s), the frontier fallback never
// ran, and 12 of the 32 GT rooms were never entered.
//
// Rule: the planner charges the simulated time between two decisions to the room it was
// working in. Once a room has been charged window_s since its reference utility was taken,
// its utility is compared with the reference: if it fell by less than min_drop_fraction of
// the reference, the room is stalled at its current utility; otherwise the reference is
// renewed (utility and charged time). A stalled room comes back when its utility exceeds
// the stalled value by more than regrow_fraction (new entities were seen in it). DsgPlanner
// tries the rooms that are not stalled first, then the frontier fallback, then the stalled
// rooms, so the rule reorders choices and never ends an exploration by itself.
#include <map>

#include "dsgx/dsg/node_symbol.h"

namespace dsgx::planner::detail {

struct RoomProgressRule {
  double window_s = 90.0;            // simulated time charged to a room between checks [s]
  double min_drop_fraction = 0.05;   // least utility drop over a window, share of the reference
  double regrow_fraction = 0.10;     // utility growth over the stalled value that revives it
};

class RoomProgress {
 public:
  explicit RoomProgress(const RoomProgressRule& rule) : rule_(rule) {}

  // Charges `elapsed_s` of simulated time to `room` (the room of the goal just finished), whose
  // utility is now `utility` [nats]; may stall it.
  void charge(dsg::NodeId room, double utility, double elapsed_s);
  // True when `room` is stalled at a utility that `utility` [nats] does not exceed by more than
  // regrow_fraction; a room that regrew is revived (its record starts afresh).
  bool stalled(dsg::NodeId room, double utility);

  std::size_t numStalled() const;

 private:
  struct Record {
    double reference_utility = 0.0;
    double charged_s = 0.0;
    bool started = false;
    bool stalled = false;
    double stalled_utility = 0.0;
  };
  RoomProgressRule rule_;
  std::map<dsg::NodeId, Record> rooms_;
};

}  // namespace dsgx::planner::detail
