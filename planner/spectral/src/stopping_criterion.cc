#include "dsgx/spectral/stopping_criterion.h"

#include <cmath>
#include <limits>

namespace dsgx::spectral {

void StoppingConfig::validate() const { validateFields(*this, "stopping"); }

StoppingCriterion::StoppingCriterion(const StoppingConfig& config) : config_(config) {
  config_.validate();
}

bool StoppingCriterion::update(double d_opt, double area_m2) {
  if (!std::isfinite(d_opt) || d_opt <= 0.0)
    throw PoseGraphError("stopping criterion: D-opt must be finite and positive");
  if (!std::isfinite(area_m2) || area_m2 < 0.0)
    throw PoseGraphError("stopping criterion: area must be finite and non-negative");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  StoppingSample s{d_opt, area_m2, kNaN, kNaN, kNaN, false};
  if (!history_.empty()) {
    const StoppingSample& prev = history_.back();
    s.delta_d_pct = 100.0 * (d_opt - prev.d_opt) / prev.d_opt;
    if (prev.area_m2 > 0.0)
      s.delta_area_pct = 100.0 * (area_m2 - prev.area_m2) / prev.area_m2;
    else
      s.delta_area_pct = area_m2 > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
    s.gamma_pct = s.delta_d_pct + std::abs(s.delta_area_pct);
    s.below = s.gamma_pct < config_.gamma_min_pct;
  }
  below_run_ = s.below ? below_run_ + 1 : 0;
  history_.push_back(s);
  if (!stopped_ && below_run_ >= config_.window) {
    stopped_ = true;
    stop_index_ = history_.size() - 1;
  }
  return stopped_;
}

}  // namespace dsgx::spectral
