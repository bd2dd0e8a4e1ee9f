#pragma once
// Configuration of the rooms and building layers (config section "rooms"): the distance
// filtration that segments the places graph into rooms, the incremental schedule, and the
// room-label model (prior and the P(object class | room class) table shared with the planner).
#include <cstdint>
#include <map>
#include <string>

#include "dsgx/core/config.h"
#include "dsgx/rooms/object_room_model.h"

namespace dsgx::rooms {

struct RoomsConfig {
  // Dilation sweep: places whose clearance `distance` >= threshold survive; thresholds run
  // from min to max in steps [m]. A doorway narrower than 2 x threshold then cuts two rooms.
  double min_dilation_m = 0.30;
  double max_dilation_m = 1.50;
  double dilation_step_m = 0.05;
  // Surviving components with fewer places are not rooms (clutter, a wide spot in a corridor).
  int min_room_places = 3;
  // Which threshold of the sweep segments the rooms:
  //  "persistence":     (default) no single threshold: each room is cut where it dies in the
  //                     filtration (persistentSeeds in room_segmentation.h);
  //  "most_components": the largest component count held for >= min_plateau_steps
  //                     consecutive thresholds (its lowest threshold);
  //  "longest_plateau": the count held for the most consecutive thresholds (ties: more
  //                     components), Hydra's "stable" choice.
  // The sweep rules need a count that holds over several thresholds; on a sparse or partial
  // places graph it rarely does, and one component then seeds one room for the whole map.
  std::string plateau_rule = "persistence";
  int min_plateau_steps = 3;
  // Furniture can split one room into two cores at the chosen threshold; a doorway instead
  // joins cores that rise well above it. Adjacent rooms whose weaker core peaks less than
  // this above the widest passage between them are merged [m] (0 = never merge).
  double min_persistence_m = 0.22;
  // Rule "persistence": a component is a room when it dies at least this far below its peak
  // [m], ...
  double min_room_persistence_m = 0.20;
  // ... at a passage of at most this clearance (a doorway is at most about 2 x this wide) [m],
  double max_door_clearance_m = 0.45;
  // ... with a seed (its own places when it dies) of at least this many places.
  int min_seed_places = 8;
  // Rule "persistence" with a PassageProbe: a component that dies less than
  // min_room_persistence_m but at least this far below its peak is a room too when its passage
  // is a doorway the probe has seen (isConfirmedDoorway: jambs and a lintel, observed surfaces)
  // [m]. A corridor rises little above a bathroom door; furniture gaps, open plan and passages
  // the map has not seen keep min_room_persistence_m.
  double min_doorway_persistence_m = 0.15;
  // ... the lintel: an observed surface above the probed point at most this high above the
  // floor (doors are ~2.0-2.1 m high, ceilings >= 2.4 m; the places' floor is up to 0.1 m low) [m].
  double max_door_height_m = 2.35;
  // Rule "persistence": a connected component of the places graph (it never dies) that holds
  // no room yet is a room of its own only with at least this many places; smaller ones are
  // fragments the places layer left apart (a few places seen through a window, a patch of a
  // room cut off from the rest) and keep no room.
  int min_isolated_room_places = 30;
  // Rule "persistence", when RoomFinder::update is given a PassageProbe (passage_probe.h): a
  // passage is a doorway only if, at some height door_probe_min_height_m ..
  // door_probe_max_height_m above the floor (step door_probe_step_m; above furniture, below the
  // top of a door), some horizontal chord through it is shorter than max_door_width_m (walls on
  // both sides). Elsewhere it is a gap between furniture or open plan and cuts no room [m].
  double door_probe_min_height_m = 1.7;
  double door_probe_max_height_m = 1.9;
  double door_probe_step_m = 0.2;
  double max_door_width_m = 1.2;
  // ... probed within this distance of the saddle edge (the edge's ends are places, up to half
  // a door from the door's plane) [m].
  double door_search_radius_m = 0.5;
  // ... from points at least this far from any surface (where the robot's centre could pass) [m].
  double door_probe_clearance_m = 0.25;
  // A full resegmentation (sweep + seeded growth + id matching) runs on every n-th update;
  // the updates in between only attach new places to the room of their neighbours.
  int resegment_every_n_updates = 10;
  // Label prior over room classes (unnormalised weights; a class not listed gets weight 1;
  // empty = uniform). Rooms without objects get the prior and the label "unknown".
  std::map<std::string, double> label_prior = {};
  // Floor of each P(o | r) (see ObjectRoomModel).
  double floor_probability = ObjectRoomModel::kDefaultFloorProbability;
  // table[room class][object class] = weight; rows are normalised (ObjectRoomModel).
  config::NestedTable object_room_table = ObjectRoomModel::defaultTable();

  template <class V>
  void declare(V& v) {
    using config::OneOf;
    using config::Range;
    v.field("min_dilation_m", min_dilation_m, "lowest dilation threshold of the sweep, m",
            Range{0.0, 10.0});
    v.field("max_dilation_m", max_dilation_m, "highest dilation threshold of the sweep, m",
            Range{0.0, 10.0});
    v.field("dilation_step_m", dilation_step_m, "step of the dilation sweep, m", Range{0.005, 5.0});
    v.field("min_room_places", min_room_places, "smallest component (places) that seeds a room",
            Range{1, 100000});
    v.field("plateau_rule", plateau_rule, "which threshold of the sweep is used",
            OneOf{{"most_components", "longest_plateau", "persistence"}});
    v.field("min_plateau_steps", min_plateau_steps,
            "consecutive thresholds a count must hold (most_components)", Range{1, 1000});
    v.field("min_persistence_m", min_persistence_m,
            "merge adjacent rooms whose weaker core rises less above their passage, m",
            Range{0.0, 10.0});
    v.field("min_room_persistence_m", min_room_persistence_m,
            "persistence rule: least rise of a room's peak above its doorway, m", Range{0.0, 10.0});
    v.field("max_door_clearance_m", max_door_clearance_m,
            "persistence rule: passages with more clearance never cut rooms, m", Range{0.0, 10.0});
    v.field("min_seed_places", min_seed_places,
            "persistence rule: least places of a room's seed", Range{1, 100000});
    v.field("min_doorway_persistence_m", min_doorway_persistence_m,
            "persistence rule with a probe: least rise above a seen doorway (jambs, lintel), m",
            Range{0.0, 10.0});
    v.field("max_door_height_m", max_door_height_m,
            "persistence rule with a probe: a doorway's lintel is at most this high, m",
            Range{0.0, 10.0});
    v.field("min_isolated_room_places", min_isolated_room_places,
            "persistence rule: least places of a places-graph component that is a room alone",
            Range{1, 100000});
    v.field("door_probe_min_height_m", door_probe_min_height_m,
            "persistence rule with a probe: lowest height above the floor probed for jambs, m",
            Range{0.0, 10.0});
    v.field("door_probe_max_height_m", door_probe_max_height_m,
            "persistence rule with a probe: highest height above the floor probed, m",
            Range{0.0, 10.0});
    v.field("door_probe_step_m", door_probe_step_m, "step between probed heights, m",
            Range{0.01, 10.0});
    v.field("max_door_width_m", max_door_width_m,
            "persistence rule with a probe: a doorway has a chord this short at jamb height, m",
            Range{0.0, 10.0});
    v.field("door_search_radius_m", door_search_radius_m,
            "persistence rule with a probe: jambs are searched this far around the passage, m",
            Range{0.0, 5.0});
    v.field("door_probe_clearance_m", door_probe_clearance_m,
            "persistence rule with a probe: least clearance of a probed point, m",
            Range{0.0, 5.0});
    v.field("resegment_every_n_updates", resegment_every_n_updates,
            "full filtration every n updates (1 = every update)", Range{1, 1000000});
    v.field("label_prior", label_prior, "prior weight per room class (missing: 1)",
            Range{0.0, 1e9});
    v.field("floor_probability", floor_probability, "floor of each P(object | room)",
            Range{1e-9, 0.02});
    v.field("object_room_table", object_room_table,
            "weights of P(object class | room class), rows normalised", Range{0.0, 1e9});
  }
};

// Validates `config` (keys under `prefix`, e.g. "rooms"): ranges, min <= max dilation, label
// prior classes, and the table (through ObjectRoomModel). Throws InputError naming the key.
void validateRoomsConfig(const RoomsConfig& config, const std::string& prefix = "rooms");

// The model of config.object_room_table / floor_probability (errors name the table's key).
ObjectRoomModel makeObjectRoomModel(const RoomsConfig& config, const std::string& prefix = "rooms");

}  // namespace dsgx::rooms
