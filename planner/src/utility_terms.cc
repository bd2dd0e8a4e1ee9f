// Entropy terms of the utility (utility.h): voxel, class distribution, object given room.
#include <cmath>

#include "dsgx/planner/utility.h"

namespace dsgx::planner {
namespace {

// -p log p with the limit 0 at p = 0.
double plogp(double p) { return p > 0.0 ? -p * std::log(p) : 0.0; }

}  // namespace

double binaryEntropy(double p) { return plogp(p) + plogp(1.0 - p); }

double ClassWeights::operator()(const std::string& class_name) const {
  auto it = weights_.find(class_name);
  return it == weights_.end() ? default_ : it->second;
}

double weightedEntropy(const std::map<std::string, double>& probabilities,
                       const ClassWeights& weights) {
  double h = 0.0;
  for (const auto& [name, p] : probabilities) h += weights(name) * plogp(p);
  return h;
}

double conditionalEntropy(const Eigen::VectorXd& object_probs,
                          const Eigen::MatrixXd& p_object_given_room,
                          const std::vector<double>& room_probs, double unknown_room_mass,
                          const std::vector<std::string>& classes, const ClassWeights& weights) {
  const auto n = object_probs.size();
  Eigen::VectorXd w(n);
  for (Eigen::Index l = 0; l < n; ++l) w[l] = weights(classes[static_cast<std::size_t>(l)]);
  const auto entropy = [&](const Eigen::VectorXd& p) {
    double h = 0.0;
    for (Eigen::Index l = 0; l < n; ++l) h += w[l] * plogp(p[l]);
    return h;
  };
  const double unconditioned = entropy(object_probs / object_probs.sum());
  double h = unknown_room_mass * unconditioned;
  for (std::size_t r = 0; r < room_probs.size(); ++r) {
    if (!(room_probs[r] > 0.0)) continue;
    const Eigen::VectorXd joint =
        object_probs.cwiseProduct(p_object_given_room.col(static_cast<Eigen::Index>(r)));
    const double z = joint.sum();
    h += room_probs[r] * (z > 0.0 ? entropy(joint / z) : unconditioned);
  }
  return h;
}

}  // namespace dsgx::planner
