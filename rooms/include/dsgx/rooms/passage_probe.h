#pragma once
// The geometry behind a passage of the places graph, for what clearance alone cannot tell: a
// doorway from a gap between furniture. Both are narrow where the robot passes, but a doorway
// is a hole in a wall: at door-jamb height (above furniture, below the top of a door, ~1.7-1.9 m
// above the floor) walls stand on both sides of it, a door's width apart. A gap between two
// tables, or a table and a wall, is open at that height on at least one side: some horizontal
// chord through it is as long as the room. `isOpenPassage` probes the chords; the
// `persistence` rule (room_segmentation.h) cuts no room at an open passage.
//
// Probes: `MeshPassageProbe` (a triangle mesh rasterised into voxels: a run's mesh.ply, the
// DSG's mesh, analytic test scenes) and `VoxelMapPassageProbe` (the live occupancy map).
// Unobserved space stops a ray like a wall does: a passage is open only where the map has seen
// open space, so without observations the clearance-only rule stands. `isConfirmedDoorway` asks
// more (jambs and a lintel, all observed surfaces) of the doorways the persistence rule cuts at a
// lower persistence (RoomsConfig::min_doorway_persistence_m).
#include <array>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "dsgx/rooms/rooms_config.h"

namespace dsgx::places {
class VoxelMap;
}

namespace dsgx::rooms {

// What stopped a probe's ray.
enum class RayStop {
  kRange,       // nothing within the range: observed free space all along
  kSurface,     // an observed surface (a mesh cell, an occupied voxel)
  kUnobserved,  // space the map never observed (treated as a wall, but no evidence of one)
};
struct ProbeRay {
  double distance_m = 0.0;  // to the stop, or the range
  RayStop stop = RayStop::kRange;
};

class PassageProbe {
 public:
  virtual ~PassageProbe() = default;
  // The ray from `origin` along the unit `direction` (any, e.g. straight up for a lintel) to the
  // first surface or unobserved point, or `max_range_m` when it stays in observed free space.
  virtual ProbeRay cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double max_range_m) const = 0;
  // Distance [m] along the horizontal unit `direction` (x, y) to the first surface or
  // unobserved point, or `max_range_m`.
  double castHorizontal(const Eigen::Vector3d& origin, const Eigen::Vector2d& direction,
                        double max_range_m) const {
    return cast(origin, {direction.x(), direction.y(), 0.0}, max_range_m).distance_m;
  }
};

// Triangles rasterised into cubes of `resolution_m` (only those reaching into [z_min_m, z_max_m]).
// Outside the mesh everything is free: the mesh is taken as the observed world.
class MeshPassageProbe : public PassageProbe {
 public:
  MeshPassageProbe(const std::vector<Eigen::Vector3d>& vertices,
                   const std::vector<std::array<std::uint32_t, 3>>& faces, double resolution_m,
                   double z_min_m, double z_max_m);
  ProbeRay cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double max_range_m) const override;
  std::size_t numOccupied() const { return occupied_.size(); }

 private:
  bool occupiedAt(const Eigen::Vector3d& p) const;
  double resolution_m_;
  std::unordered_set<std::uint64_t> occupied_;
};

// The occupancy layer of a live map: a voxel stops the ray when it is unobserved or its
// occupancy probability is above 0.5. The map must outlive the probe.
class VoxelMapPassageProbe : public PassageProbe {
 public:
  explicit VoxelMapPassageProbe(const places::VoxelMap& map);
  ProbeRay cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double max_range_m) const override;

 private:
  const places::VoxelMap& map_;
  double step_m_;
};

// Whether the passage along the segment a-b (place centres: the saddle edge) is open at
// door-jamb height: at every height floor_z_m + door_probe_min_height_m ..
// door_probe_max_height_m (step door_probe_step_m) and every point within door_search_radius_m
// of the segment (a 5 cm grid, nearest first: the narrowest spot of a passage can lie just
// inside a room, beside its door) at least door_probe_clearance_m from every observed surface (a
// point grazing a wall sees chords along its bumps; unobserved space near a point does not skip
// it, its short rays make the passage narrow), every horizontal chord through the point
// (kProbeDirections directions over 180 deg) is at least max_door_width_m long. False as soon
// as one chord is shorter (walls a door's width apart), and false when no point is clear of the
// surfaces (no evidence of openness). Cost: a doorway is usually found at the
// first points; an open passage tests them all (~1e6 cell lookups).
inline constexpr int kProbeDirections = 8;
bool isOpenPassage(const PassageProbe& probe, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double floor_z_m, const RoomsConfig& config);

// Whether the passage along the saddle edge a-b is a doorway the probe has seen, not only a
// narrow spot: at some point and height sampled as in isOpenPassage, a horizontal chord
// shorter than max_door_width_m ends at observed surfaces on both sides (the jambs; unobserved
// space is no jamb), crosses the saddle edge (extended by door_search_radius_m at both ends:
// the edge's ends are places either side of the door, or both just inside it), and an observed
// surface lies above the point below floor_z_m + max_door_height_m (the lintel). A corridor
// narrower than a door has the chord everywhere but no lintel (its ceiling is higher); a
// neighbouring door within the search radius has both but its chord runs along the edge, not
// across it. Costs like isOpenPassage on a passage that is no doorway (every point tested).
bool isConfirmedDoorway(const PassageProbe& probe, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double floor_z_m, const RoomsConfig& config);

}  // namespace dsgx::rooms
