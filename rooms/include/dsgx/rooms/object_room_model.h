#pragma once
// P(object class | room class): the one table of object-room co-occurrence that the rooms
// module uses to label rooms (naive Bayes over the objects a room contains) and that the
// planner's semantic utility uses for a room's class entropy (thesis eq. 7.24).
//
// Semantics: for each room class r, P(. | r) is a categorical distribution over the object
// classes of the label set (mesh::classNames(), structure classes excluded): "an object seen
// in a room of class r is of class o". Each row sums to 1; classes a row does not list share
// the row's remaining mass equally (at least `floor_probability` each, then renormalised).
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace dsgx::rooms {

class ObjectRoomModel {
 public:
  // table[room class][object class] = weight (any positive scale; rows are normalised).
  // Throws InputError naming the room/object class when a class is unknown or a weight is
  // negative or not finite.
  using Table = std::map<std::string, std::map<std::string, double>>;
  ObjectRoomModel(const Table& table, double floor_probability);
  // dsgx's default table (rooms/src/object_room_model.cc): kitchen, bedroom, bathroom,
  // living_room, dining_room, office, corridor, ... — the room labels the ground truth uses.
  // Built from defaultTable() and kDefaultFloorProbability.
  static ObjectRoomModel defaults();
  // The default table itself (weights on a 0-10 "how typical" scale; provenance in
  // rooms/src/object_room_table.cc). RoomsConfig starts from it.
  static Table defaultTable();
  // Default floor for each P(o | r): about a tenth of the uniform 1/46.
  static constexpr double kDefaultFloorProbability = 0.002;

  // Room classes, sorted; index r of the vectors below.
  const std::vector<std::string>& roomClasses() const { return room_classes_; }
  // Object classes (non-structure label set classes), in label-set order; index o.
  const std::vector<std::string>& objectClasses() const { return object_classes_; }
  // P(o | r) (0 for a class outside the label set); throws NotFoundError for an unknown room.
  double probability(std::string_view object_class, std::string_view room_class) const;
  // |object classes| x |room classes| matrix of P(o | r); columns sum to 1.
  const Eigen::MatrixXd& matrix() const { return p_object_given_room_; }

  // Posterior over room classes given the class distributions of the objects seen in a room
  // (each a vector over objectClasses(), summing to 1), uniform prior:
  //   P(r | O) ∝ prod_i sum_o P(o_i = o) P(o | r).
  // Empty input gives the uniform distribution.
  Eigen::VectorXd roomPosterior(const std::vector<Eigen::VectorXd>& object_class_probs) const;
  // The same with a prior over roomClasses() (non-negative, positive sum; need not be
  // normalised). Throws InputError on a prior or distribution of the wrong size.
  Eigen::VectorXd roomPosterior(const std::vector<Eigen::VectorXd>& object_class_probs,
                                const Eigen::VectorXd& prior) const;

  // Index of a class in roomClasses() / objectClasses(), or nullopt.
  std::optional<std::size_t> findRoomIndex(std::string_view room_class) const;
  std::optional<std::size_t> findObjectIndex(std::string_view object_class) const;

  // Room-determining object class: max_r P(o|r) / min_r P(o|r) > ratio.
  bool isRoomDetermining(std::string_view object_class, double ratio) const;

 private:
  std::vector<std::string> room_classes_;
  std::vector<std::string> object_classes_;
  Eigen::MatrixXd p_object_given_room_;
};

}  // namespace dsgx::rooms
