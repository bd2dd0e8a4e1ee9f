#pragma once
// The ground-truth tour's object visibility (mesh::ObjectVisibility) from the scene's geometry:
// a camera at eye height over a robot position, turning in place level and tilted up, sees a
// GT object when a ray from the eye to one of its sample points — the box centre and the
// points halfway from it to the box's 8 corners and 6 face centres — first hits a triangle of
// that object's instance, within range_m and inside the vertical field of view of the level
// or the tilted camera. It is what the tour needs to find the objects its room viewpoints miss
// (a chair behind a table, a lamp round a corner), not a rendering: partial occlusion of the
// other sample points does not matter.
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene.h"
#include "dsgx/render/sensor.h"

namespace dsgx::render {

struct TourCamera {
  double eye_z_m = 1.0;             // camera height above the world origin [m] (floor + height)
  double pitch_rad = 0.2;           // the level camera's pitch (positive looks down)
  double look_up_rad = 0.5;         // the tilted turn's tilt above it (0 = no tilted turn)
  double vertical_fov_rad = 0.817;  // the camera's vertical field of view
  double range_m = 4.0;             // farthest sample point that counts
};

// The visibility test; `raycast` and `scene` must outlive the returned function.
mesh::ObjectVisibility tourVisibility(const RaycastScene& raycast, const mesh::Scene& scene,
                                      const TourCamera& camera);

// The ground-truth tour of `scene` with its object viewpoints (mesh::groundTruthTour with
// tourVisibility): the camera `camera_height_m` above the start's floor, pitched `pitch_rad`,
// tilted by tour.look_up_rad, range tour.object_seen_range_m. Throws as groundTruthTour.
std::vector<mesh::TourPose> sceneTour(const mesh::Scene& scene, const mesh::TourConfig& tour,
                                      const CameraConfig& camera, double camera_height_m, double pitch_rad);

}  // namespace dsgx::render
