#pragma once
// TUM trajectory files: one pose per line, "t x y z qx qy qz qw" (seconds, metres, unit
// quaternion of T_world_sensor in the optical frame); '#' starts a comment line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dsgx/builder/mapping_session.h"

namespace dsgx::app {

// Throws InputError naming the file and line: wrong field count, a non-number, a non-finite
// value, a quaternion far from unit norm, or times that go backwards.
std::vector<builder::TrajectorySample> readTumTrajectory(const std::filesystem::path& path);
std::vector<builder::TrajectorySample> parseTumTrajectory(std::string_view text,
                                                          const std::string& source);
std::string tumLine(double t_s, const Eigen::Isometry3d& T_world_sensor);

}  // namespace dsgx::app
