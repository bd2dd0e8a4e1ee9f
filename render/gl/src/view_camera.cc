#include "dsgx/render/gl/view_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "dsgx/core/error.h"

namespace dsgx::render::gl {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::vector<Eigen::Vector3d> corners(const Eigen::AlignedBox3d& b) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 8; ++k)
    out.push_back(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
  return out;
}

// A unit vector perpendicular to `forward` as close as possible to world z (image up).
Eigen::Vector3d upFor(const Eigen::Vector3d& forward) {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - forward * forward.z();
  if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitY() - forward * forward.y();
  return up.normalized();
}

}  // namespace

Eigen::Matrix4d ViewCamera::viewMatrix() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d ViewCamera::projectionMatrix(double aspect) const {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double n = near_m, f = far_m;
  if (orthographic) {
    const double top = 0.5 * ortho_height_m, right = top * aspect;
    p(0, 0) = 1.0 / right;
    p(1, 1) = 1.0 / top;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y_deg * kDegToRad);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

std::optional<Eigen::Vector2d> ViewCamera::project(const Eigen::Vector3d& p, int width,
                                                   int height) const {
  const Eigen::Vector4d clip =
      projectionMatrix(static_cast<double>(width) / height) * viewMatrix() * p.homogeneous();
  if (clip.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (ndc.z() < -1.0 || ndc.z() > 1.0) return std::nullopt;
  return Eigen::Vector2d(0.5 * (ndc.x() + 1.0) * width, 0.5 * (1.0 - ndc.y()) * height);
}

void ViewCamera::fitDepthRange(const Eigen::AlignedBox3d& bounds) {
  if (bounds.isEmpty()) return;
  const Eigen::Vector3d f = (target - eye).normalized();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& c : corners(bounds)) {
    const double d = (c - eye).dot(f);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double slack = 0.02 * (hi - lo) + 0.1;
  far_m = std::max(hi + slack, 1.0);
  near_m = orthographic ? lo - slack : std::max({lo - slack, 0.05, far_m * 1e-4});
}

ViewCamera orbitCamera(const Eigen::AlignedBox3d& bounds, double aspect, double fov_y_deg,
                       double azimuth_deg, double elevation_deg, double margin) {
  const Eigen::AlignedBox3d b =
      bounds.isEmpty() ? Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1)) : bounds;
  return orbitCamera(corners(b), aspect, fov_y_deg, azimuth_deg, elevation_deg, margin);
}

ViewCamera orbitCamera(const std::vector<Eigen::Vector3d>& points, double aspect, double fov_y_deg,
                       double azimuth_deg, double elevation_deg, double margin) {
  ViewCamera cam;
  cam.fov_y_deg = fov_y_deg;
  Eigen::AlignedBox3d b;
  for (const auto& p : points) b.extend(p);
  if (b.isEmpty()) b = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
  const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
  const Eigen::Vector3d back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  cam.up = upFor(-back);
  const Eigen::Vector3d right = (-back).cross(cam.up).normalized();
  const double ty = std::tan(0.5 * fov_y_deg * kDegToRad), tx = ty * aspect;
  cam.target = b.center();
  double distance = 0.1;
  // Fit, then re-aim at the middle of the points' projection and fit again: a few rounds
  // centre the picture (each round shrinks the off-centre share).
  for (int round = 0; round < 4; ++round) {
    // Each point must lie inside the frustum: |x| <= (D - z) tx / margin, same for y.
    distance = 0.1;
    for (const auto& c : points) {
      const Eigen::Vector3d r = c - cam.target;
      const double z = r.dot(back);
      distance = std::max({distance, z + std::abs(r.dot(right)) * margin / tx,
                           z + std::abs(r.dot(cam.up)) * margin / ty});
    }
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (const auto& c : points) {
      const Eigen::Vector3d r = c - cam.target;
      const double depth = distance - r.dot(back);
      x_lo = std::min(x_lo, r.dot(right) / depth), x_hi = std::max(x_hi, r.dot(right) / depth);
      y_lo = std::min(y_lo, r.dot(cam.up) / depth), y_hi = std::max(y_hi, r.dot(cam.up) / depth);
    }
    cam.target += distance * (0.5 * (x_lo + x_hi) * right + 0.5 * (y_lo + y_hi) * cam.up);
  }
  distance = 0.1;
  for (const auto& c : points) {
    const Eigen::Vector3d r = c - cam.target;
    const double z = r.dot(back);
    distance = std::max({distance, z + std::abs(r.dot(right)) * margin / tx,
                         z + std::abs(r.dot(cam.up)) * margin / ty});
  }
  cam.eye = cam.target + distance * back;
  cam.fitDepthRange(b);
  return cam;
}

ViewCamera topCamera(const Eigen::AlignedBox3d& bounds, double aspect, double margin) {
  ViewCamera cam;
  const Eigen::AlignedBox3d b =
      bounds.isEmpty() ? Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1)) : bounds;
  cam.orthographic = true;
  cam.target = b.center();
  cam.eye = Eigen::Vector3d(cam.target.x(), cam.target.y(), b.max().z() + 10.0);
  cam.target.z() = b.min().z();
  cam.up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e = b.sizes();
  cam.ortho_height_m = std::max({e.y(), e.x() / aspect, 1e-3}) * margin;
  cam.fitDepthRange(b);
  return cam;
}

ViewCamera poseCamera(const Eigen::Vector3d& eye, double yaw_deg, double pitch_deg, double fov_y_deg) {
  ViewCamera cam;
  cam.fov_y_deg = fov_y_deg;
  const double y = yaw_deg * kDegToRad, p = pitch_deg * kDegToRad;
  const Eigen::Vector3d f(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
  cam.eye = eye;
  cam.target = eye + f;
  cam.up = upFor(f);
  if (std::abs(f.z()) > 1.0 - 1e-9) cam.up = Eigen::Vector3d(std::cos(y), std::sin(y), 0.0);
  cam.near_m = 0.05;
  cam.far_m = 500.0;
  return cam;
}

ViewCamera parsePoseCamera(const std::string& text, double fov_y_deg) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (item.empty() || used != item.size() || !std::isfinite(x))
      throw InputError("camera '" + text + "': '" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != 5)
    throw InputError("camera '" + text + "': expected orbit, top or x,y,z,yaw_deg,pitch_deg");
  if (std::abs(v[4]) > 90.0)
    throw InputError("camera '" + text + "': pitch " + item + " is outside [-90, 90] degrees");
  return poseCamera({v[0], v[1], v[2]}, v[3], v[4], fov_y_deg);
}

}  // namespace dsgx::render::gl
