#pragma once
// The spectral stopping criterion of thesis eq. 5.15 (§5.3.2):
//
//   Γ_t = ΔD_t + |ΔA_t|,   ΔD_t = 100 (D_t − D_{t−1}) / D_{t−1},   ΔA_t = 100 (A_t − A_{t−1}) / A_{t−1}
//
// with D the pose graph's D-opt (Laplacian estimate, eq. 4.37) and A the observed floor area
// [m²], both sampled once per decision; Δ are percentage variations from the immediately
// preceding decision. ΔD is signed: exploration that loses localisation information is allowed
// to continue only while the map grows more than the information drops; the area term is
// absolute so that a map shrinking after a loop closure does not trigger the stop.
// Rule: stop (latched) as soon as Γ < gamma_min_pct at each of the last `window` consecutive
// decisions (thesis: Γ_min = 2 %, w = 3). The first sample has no Γ. A previous area of 0 m²
// gives ΔA = 0 if the area is still 0 and +∞ otherwise (growth from nothing never stops).
#include <cstddef>
#include <string>
#include <vector>

#include "dsgx/spectral/config_fields.h"

namespace dsgx::spectral {

struct StoppingConfig {
  double gamma_min_pct = 2.0;  // Γ_min [%]
  int window = 3;              // w: consecutive decisions with Γ < Γ_min

  template <class V, class Range = config::Range>
  void declare(V& v) {
    v.field("gamma_min_pct", gamma_min_pct, "Gamma_min of eq. 5.15 [%]", Range{0.0, 1000.0});
    v.field("window", window, "decisions with Gamma < Gamma_min before stopping",
            Range{1, 1000});
  }
  void validate() const;  // throws PoseGraphError naming the key
};

struct StoppingSample {
  double d_opt = 0.0;
  double area_m2 = 0.0;
  double delta_d_pct = 0.0;     // NaN for the first sample
  double delta_area_pct = 0.0;  // NaN for the first sample
  double gamma_pct = 0.0;       // NaN for the first sample
  bool below = false;           // Γ < Γ_min
};

class StoppingCriterion {
 public:
  static constexpr const char* kStopReason = "spectral";  // summary.json `stop_reason`

  explicit StoppingCriterion(const StoppingConfig& config = {});

  // Feeds one decision's D-opt (> 0, finite) and observed area (≥ 0 m²); returns shouldStop().
  bool update(double d_opt, double area_m2);
  bool shouldStop() const { return stopped_; }
  // Index (into history()) of the sample at which the stop fired, if it did.
  std::size_t stopIndex() const { return stop_index_; }
  int consecutiveBelow() const { return below_run_; }
  const std::vector<StoppingSample>& history() const { return history_; }
  const StoppingConfig& config() const { return config_; }

 private:
  StoppingConfig config_;
  std::vector<StoppingSample> history_;
  int below_run_ = 0;
  bool stopped_ = false;
  std::size_t stop_index_ = 0;
};

}  // namespace dsgx::spectral
