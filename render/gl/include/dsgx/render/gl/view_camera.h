#pragma once
// Cameras of the layered 3D view, in the z-up world [m]. The same matrices drive the OpenGL
// renderer and `project`, so a caller (or a test) knows the pixel where a 3D point lands.
// Pixel coordinates: x to the right, y down, pixel (u, v) covering [u, u + 1) x [v, v + 1).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dsgx::render::gl {

struct ViewCamera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 10);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  bool orthographic = false;
  double fov_y_deg = 35.0;      // perspective
  double ortho_height_m = 10.0;  // orthographic: world height of the image
  double near_m = 0.05;
  double far_m = 100.0;

  // World -> eye (OpenGL convention: looking down -z, y up).
  Eigen::Matrix4d viewMatrix() const;
  // Eye -> clip for an image of aspect width / height (OpenGL clip space, z in [-w, w]).
  Eigen::Matrix4d projectionMatrix(double aspect) const;
  // The pixel a world point projects to in a width x height image; nullopt when it lies
  // behind the camera or outside the near..far range.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p, int width, int height) const;
  // Sets near_m / far_m to enclose `bounds` as seen from the eye (depth precision).
  void fitDepthRange(const Eigen::AlignedBox3d& bounds);
};

// A perspective 3/4 view from above: the eye at `azimuth_deg` about world z (0 = +x) and
// `elevation_deg` above the horizon, far enough that the whole `bounds` fits the image.
ViewCamera orbitCamera(const Eigen::AlignedBox3d& bounds, double aspect, double fov_y_deg,
                       double azimuth_deg, double elevation_deg, double margin = 1.05);
// The same view fit to a set of points (what is drawn, not its box): the aim is shifted so the
// points' projection is centred, and the eye is as close as lets every point in the image.
ViewCamera orbitCamera(const std::vector<Eigen::Vector3d>& points, double aspect, double fov_y_deg,
                       double azimuth_deg, double elevation_deg, double margin = 1.05);
// Top-down orthographic view (image up = world +y) of `bounds`.
ViewCamera topCamera(const Eigen::AlignedBox3d& bounds, double aspect, double margin = 1.05);
// An explicit pose: eye at (x, y, z), heading `yaw_deg` about world z (0 = +x), `pitch_deg`
// above the horizon (negative looks down).
ViewCamera poseCamera(const Eigen::Vector3d& eye, double yaw_deg, double pitch_deg,
                      double fov_y_deg);
// Parses "x,y,z,yaw_deg,pitch_deg"; throws InputError naming the text.
ViewCamera parsePoseCamera(const std::string& text, double fov_y_deg);

}  // namespace dsgx::render::gl
