#include "dsgx/render/tour_visibility.h"

#include <array>
#include <cmath>

#include "dsgx/render/camera.h"

namespace dsgx::render {
namespace {

// The box centre and the points halfway to its corners and face centres, world frame.
std::vector<Eigen::Vector3d> samplePoints(const mesh::OrientedBox& box) {
  std::vector<Eigen::Vector3d> out = {box.center};
  const Eigen::Vector3d h = box.half_extents_m / 2;
  for (int i = 0; i < 8; ++i)
    out.push_back(box.center + box.rotation * Eigen::Vector3d((i & 1) ? h.x() : -h.x(),
                                                              (i & 2) ? h.y() : -h.y(),
                                                              (i & 4) ? h.z() : -h.z()));
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {-1.0, 1.0}) {
      Eigen::Vector3d local = Eigen::Vector3d::Zero();
      local[axis] = sign * h[axis];
      out.push_back(box.center + box.rotation * local);
    }
  return out;
}

}  // namespace

mesh::ObjectVisibility tourVisibility(const RaycastScene& raycast, const mesh::Scene& scene,
                                      const TourCamera& camera) {
  // Elevations (positive up) a level or tilted camera covers.
  const double lowest = -camera.pitch_rad - camera.vertical_fov_rad / 2;
  const double highest = -camera.pitch_rad + camera.vertical_fov_rad / 2 + camera.look_up_rad;
  return [&raycast, &scene, camera, lowest, highest](const Eigen::Vector2d& xy, const mesh::GtObject& object) {
    const Eigen::Vector3d eye(xy.x(), xy.y(), camera.eye_z_m);
    const double beyond_m = object.box.half_extents_m.norm();
    for (const Eigen::Vector3d& p : samplePoints(object.box)) {
      const Eigen::Vector3d d = p - eye;
      const double dist = d.norm();
      if (dist < 1e-6 || dist > camera.range_m) continue;
      const double elevation = std::atan2(d.z(), d.head<2>().norm());
      if (elevation < lowest || elevation > highest) continue;
      const auto hit = raycast.castRay(eye, d / dist, 0.0, dist + beyond_m);
      if (hit && scene.instances()[hit->instance_index].id.value == object.instance) return true;
    }
    return false;
  };
}

std::vector<mesh::TourPose> sceneTour(const mesh::Scene& scene, const mesh::TourConfig& tour,
                                      const CameraConfig& camera, double camera_height_m, double pitch_rad) {
  const mesh::GroundTruth& gt = scene.ground_truth;
  if (!tour.object_viewpoints || !gt.start || scene.triangleCount() == 0) return mesh::groundTruthTour(gt, tour);
  const RaycastScene raycast(scene);
  const TourCamera view{gt.start->position.z() + camera_height_m, pitch_rad, tour.look_up_rad,
                        Intrinsics::fromConfig(camera).verticalFovDeg() * M_PI / 180.0,
                        tour.object_seen_range_m};
  return mesh::groundTruthTour(gt, tour, tourVisibility(raycast, scene, view));
}

}  // namespace dsgx::render
