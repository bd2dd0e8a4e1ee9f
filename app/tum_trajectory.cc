#include "tum_trajectory.h"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "dsgx/core/error.h"
#include "dsgx/core/io.h"

namespace dsgx::app {

std::string tumLine(double t, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return fmt::format("{:.3f} {:.6f} {:.6f} {:.6f} {:.9f} {:.9f} {:.9f} {:.9f}\n", t, p.x(), p.y(),
                     p.z(), q.x(), q.y(), q.z(), q.w());
}

std::vector<builder::TrajectorySample> parseTumTrajectory(std::string_view text,
                                                          const std::string& source) {
  std::vector<builder::TrajectorySample> out;
  std::istringstream in{std::string(text)};
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    int n = 0;
    std::string token;
    while (fields >> token) {
      if (n == 8) throw InputError(fmt::format("{}:{}: more than 8 fields", source, number));
      try {
        std::size_t used = 0;
        v[n] = std::stod(token, &used);
        if (used != token.size()) throw std::invalid_argument(token);
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}:{}: field {} '{}' is not a number", source, number, n + 1, token));
      }
      if (!std::isfinite(v[n]))
        throw InputError(fmt::format("{}:{}: field {} is not finite", source, number, n + 1));
      ++n;
    }
    if (n != 8)
      throw InputError(fmt::format("{}:{}: expected 8 fields (t x y z qx qy qz qw), got {}", source,
                                   number, n));
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw InputError(fmt::format("{}:{}: quaternion norm {:.6f} is not 1", source, number, q.norm()));
    if (!out.empty() && v[0] < out.back().t_s)
      throw InputError(fmt::format("{}:{}: time {} goes backwards (previous {})", source, number,
                                   v[0], out.back().t_s));
    builder::TrajectorySample s;
    s.t_s = v[0];
    s.T_world_sensor.linear() = q.normalized().toRotationMatrix();
    s.T_world_sensor.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(s);
  }
  return out;
}

std::vector<builder::TrajectorySample> readTumTrajectory(const std::filesystem::path& path) {
  return parseTumTrajectory(core::readFile(path), path.string());
}

}  // namespace dsgx::app
