#pragma once
// What DsgPlanner remembers of the targets it gave viewpoints, keyed by where they are rather
// than by node id. Private to planner/src.
//
// Why: the places front end re-extracts a region's places as the map grows, and a re-extracted
// place keeps its id only when its new seed lies within the compression distance of an old
// place of the same region; otherwise it comes back under a new id at (nearly) the same spot.
// The planner's per-target bookkeeping (visits, passive-visibility sectors, dropped targets)
// keyed by id then forgot every visit: on a generated 80 m² office floor 41 of 95 goals were
// within 0.5 m of an earlier goal with another id, and the robot spent 250 of 300 s
// revisiting the tall free space of one room whose upper voxels its camera cannot see.
//
// A target is the same as a remembered one of the same kind (place, object, or frontier
// cluster: the id's symbol prefix, see frontierKey) when their
// centres are closer than max(match_distance_m, match_radius_fraction x the smaller radius).
// With the fraction 1 (DsgPlanner's default) each centre lies inside the other's sphere: the
// tall free space of a room holds many overlapping places (centres 0.1-1 m apart, radii
// 1.2-1.7 m) whose upper voxels no level-ish camera in the room can see, and a visit of one
// left the others' utility unchanged (86 of 93 visited targets kept > 70 % of it). The nearest remembered centre
// wins (ties: the lower id). Entries keep the centre and radius of their first visit, so a
// chain of small moves cannot drag an entry across a room.
#include <map>
#include <optional>

#include <Eigen/Core>

#include "dsgx/dsg/node_symbol.h"
#include "dsgx/planner/viewpoints.h"

namespace dsgx::planner::detail {

// The id a frontier cluster attached to `place` is remembered under when its visits are its
// own (DsgPlanner's frontier_own_memory): the place's index under prefix kFrontierPrefix.
inline constexpr char kFrontierPrefix = 'f';
inline dsg::NodeId frontierKey(dsg::NodeId place) {
  return dsg::NodeSymbol(kFrontierPrefix, dsg::NodeSymbol(place).index());
}

class TargetMemory {
 public:
  TargetMemory(double match_distance_m, double match_radius_fraction)
      : match_distance_m_(match_distance_m), match_radius_fraction_(match_radius_fraction) {}

  // The id under which `target` is remembered: the matching entry's, else target.id.
  dsg::NodeId canonicalId(const ViewTarget& target) const;
  // Remembers `target` under `canonical` (a no-op when that id is remembered already).
  void remember(dsg::NodeId canonical, const ViewTarget& target);

  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    Eigen::Vector3d centre;
    double radius_m = 0.0;
    bool object = false;
    char prefix = 0;  // of the id remembered: the kind
  };
  double match_distance_m_;
  double match_radius_fraction_;
  std::map<dsg::NodeId, Entry> entries_;
};

}  // namespace dsgx::planner::detail
