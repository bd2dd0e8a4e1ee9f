#include "dsgx/rooms/object_room_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"

namespace dsgx::rooms {
namespace {

// Non-structure classes of the label set, in label-set order ("other" included).
std::vector<std::string> objectClassList() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < mesh::classCount(); ++i) {
    const mesh::ClassId id{static_cast<std::uint16_t>(i)};
    if (!mesh::isStructure(id)) out.emplace_back(mesh::className(id));
  }
  return out;
}

}  // namespace

ObjectRoomModel::ObjectRoomModel(const Table& table, double floor_probability)
    : object_classes_(objectClassList()) {
  if (table.empty()) throw InputError("object-room table: no room classes");
  if (!std::isfinite(floor_probability) || floor_probability <= 0.0 ||
      floor_probability * static_cast<double>(object_classes_.size()) >= 1.0)
    throw InputError("object-room table: floor_probability " + std::to_string(floor_probability) +
                     " must be in (0, 1 / number of object classes)");
  std::map<std::string, std::size_t> object_index;
  for (std::size_t o = 0; o < object_classes_.size(); ++o) object_index[object_classes_[o]] = o;

  for (const auto& [room, row] : table) {
    if (room.empty()) throw InputError("object-room table: empty room class name");
    room_classes_.push_back(room);
  }
  p_object_given_room_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(object_classes_.size()),
                                               static_cast<Eigen::Index>(room_classes_.size()));
  Eigen::Index r = 0;
  for (const auto& [room, row] : table) {
    Eigen::VectorXd column = Eigen::VectorXd::Zero(p_object_given_room_.rows());
    for (const auto& [object, weight] : row) {
      auto it = object_index.find(object);
      if (it == object_index.end())
        throw InputError("object-room table: room '" + room + "': unknown object class '" +
                         object + "' (not a non-structure class of the label set)");
      if (!std::isfinite(weight) || weight < 0.0)
        throw InputError("object-room table: room '" + room + "', object '" + object +
                         "': weight " + std::to_string(weight) + " must be finite and >= 0");
      column[static_cast<Eigen::Index>(it->second)] = weight;
    }
    const double total = column.sum();
    if (total > 0.0) column /= total;
    // Every class keeps at least the floor so that one unexpected object cannot veto a room.
    column = column.cwiseMax(floor_probability);
    p_object_given_room_.col(r++) = column / column.sum();
  }
}

double ObjectRoomModel::probability(std::string_view object_class,
                                    std::string_view room_class) const {
  auto rit = std::find(room_classes_.begin(), room_classes_.end(), room_class);
  if (rit == room_classes_.end())
    throw NotFoundError("object-room model: unknown room class '" + std::string(room_class) + "'");
  auto oit = std::find(object_classes_.begin(), object_classes_.end(), object_class);
  if (oit == object_classes_.end()) return 0.0;
  return p_object_given_room_(oit - object_classes_.begin(), rit - room_classes_.begin());
}

Eigen::VectorXd ObjectRoomModel::roomPosterior(
    const std::vector<Eigen::VectorXd>& object_class_probs) const {
  const Eigen::Index n = static_cast<Eigen::Index>(room_classes_.size());
  return roomPosterior(object_class_probs, Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n)));
}

Eigen::VectorXd ObjectRoomModel::roomPosterior(const std::vector<Eigen::VectorXd>& object_class_probs,
                                               const Eigen::VectorXd& prior) const {
  const Eigen::Index n = static_cast<Eigen::Index>(room_classes_.size());
  if (prior.size() != n || (prior.array() < 0.0).any() || !(prior.sum() > 0.0))
    throw InputError("object-room model: room prior must have one non-negative entry per room "
                     "class and a positive sum");
  // Log space: a room with dozens of objects would underflow a product of probabilities.
  Eigen::VectorXd log_post = prior.array().log();
  for (const auto& p : object_class_probs) {
    if (p.size() != p_object_given_room_.rows())
      throw InputError("object-room model: object class distribution has " +
                       std::to_string(p.size()) + " entries, expected " +
                       std::to_string(p_object_given_room_.rows()));
    const Eigen::VectorXd likelihood = p_object_given_room_.transpose() * p;
    log_post += likelihood.array().max(std::numeric_limits<double>::min()).log().matrix();
  }
  const double max_log = log_post.maxCoeff();
  Eigen::VectorXd post = (log_post.array() - max_log).exp();
  return post / post.sum();
}

bool ObjectRoomModel::isRoomDetermining(std::string_view object_class, double ratio) const {
  auto oit = std::find(object_classes_.begin(), object_classes_.end(), object_class);
  if (oit == object_classes_.end()) return false;
  const auto row = p_object_given_room_.row(oit - object_classes_.begin());
  return row.maxCoeff() > ratio * row.minCoeff();
}

std::optional<std::size_t> ObjectRoomModel::findRoomIndex(std::string_view room_class) const {
  auto it = std::find(room_classes_.begin(), room_classes_.end(), room_class);
  if (it == room_classes_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - room_classes_.begin());
}

std::optional<std::size_t> ObjectRoomModel::findObjectIndex(std::string_view object_class) const {
  auto it = std::find(object_classes_.begin(), object_classes_.end(), object_class);
  if (it == object_classes_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - object_classes_.begin());
}

ObjectRoomModel ObjectRoomModel::defaults() { return ObjectRoomModel(defaultTable(), kDefaultFloorProbability); }

}  // namespace dsgx::rooms
