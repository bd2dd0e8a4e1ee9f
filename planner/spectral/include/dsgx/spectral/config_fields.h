#pragma once
// Range checking of the spectral Config structs without depending on dsgx::core.
//
// The integration Configs (agent graph, hallucination, stopping) declare their fields once, in
// dsgx's visitor style (core/include/dsgx/core/config.h):
//
//   template <class V, class Range = config::Range>
//   void declare(V& v) { v.field("radius_m", radius_m, "doc", Range{0.1, 10.0}); }
//
// `config::Range` is only forward-declared here: the default template argument is resolved
// when a dsgx::core visitor instantiates declare() (with config.h included), so dsgx::core's
// readers, writers and validateConfig() work unchanged. Inside this library the same
// declaration is instantiated with spectral::FieldRange by validateFields(), which throws a
// PoseGraphError naming the key — the ranges are written once.
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::config {
struct Range;  // defined in dsgx/core/config.h (not needed by this library)
}  // namespace dsgx::config

namespace dsgx::spectral {

// Inclusive numeric range, with the same layout as dsgx::config::Range.
struct FieldRange {
  double lo;
  double hi;
};

namespace detail {

class FieldChecker {
 public:
  explicit FieldChecker(std::string prefix) : prefix_(std::move(prefix)) {}

  template <typename T, typename C = FieldRange>
  void field(const std::string& name, T& member, const char* /*doc*/, const C& range = {-HUGE_VAL, HUGE_VAL}) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool> &&
                  std::is_same_v<C, FieldRange>) {
      const double v = static_cast<double>(member);
      if (!std::isfinite(v) || v < range.lo || v > range.hi) {
        std::ostringstream s;
        s << "config key '" << key(name) << "': value " << v << " is out of range [" << range.lo
          << ", " << range.hi << "]";
        throw PoseGraphError(s.str());
      }
    }
  }

  template <typename S>
  void section(const std::string& name, S& sub) {
    FieldChecker nested(key(name));
    sub.template declare<FieldChecker, FieldRange>(nested);
  }

  std::string key(const std::string& name) const {
    return prefix_.empty() ? name : prefix_ + "." + name;
  }

 private:
  std::string prefix_;
};

}  // namespace detail

// Checks every declared field of `config` against its range; throws PoseGraphError naming
// "<prefix>.<key>", the value and the range.
template <typename C>
void validateFields(const C& config, const std::string& prefix) {
  detail::FieldChecker checker(prefix);
  const_cast<C&>(config).template declare<detail::FieldChecker, FieldRange>(checker);
}

}  // namespace dsgx::spectral
