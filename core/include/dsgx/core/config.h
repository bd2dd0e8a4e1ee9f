#pragma once
// Typed configuration. Every component has a `Config` struct whose defaults are written once,
// as member initialisers, with units in field names. The struct declares its fields once:
//
//   struct FooConfig {
//     double voxel_size_m = 0.10;
//     std::string mode = "map";
//     template <class V> void declare(V& v) {
//       v.field("voxel_size_m", voxel_size_m, "voxel edge length", Range{0.01, 1.0});
//       v.field("mode", mode, "navigation mode", OneOf{{"map", "ground_truth"}});
//     }
//   };
//
// and the visitors below read it from JSON/YAML (unknown keys and bad values are InputErrors
// naming the key, the value and the allowed range), write it back, and validate it (each
// component's constructor calls `validateConfig`).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsgx/core/error.h"

namespace dsgx::config {

// Inclusive numeric range.
struct Range {
  double lo;
  double hi;
};
// Allowed string values.
struct OneOf {
  std::vector<std::string> values;
};
// No constraint beyond the type.
struct Any {};

// A two-level table of numbers, e.g. P(object class | room class): {row: {column: value}}.
using NestedTable = std::map<std::string, std::map<std::string, double>>;

namespace detail {

inline std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

inline std::string describe(const Range& r) {
  std::ostringstream s;
  s << "[" << r.lo << ", " << r.hi << "]";
  return s.str();
}
inline std::string describe(const OneOf& o) {
  std::string s = "one of {";
  for (std::size_t i = 0; i < o.values.size(); ++i) s += (i ? ", " : "") + o.values[i];
  return s + "}";
}

template <typename T>
void check(const std::string& key, const T& value, const Any&) {}

template <typename T>
void check(const std::string& key, const T& value, const Range& r) {
  auto one = [&](double v) {
    if (!std::isfinite(v) || v < r.lo || v > r.hi) {
      std::ostringstream s;
      s << "config key '" << key << "': value " << v << " is out of range " << describe(r);
      throw InputError(s.str());
    }
  };
  if constexpr (std::is_arithmetic_v<T>) {
    one(static_cast<double>(value));
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    for (double v : value) one(v);
  } else if constexpr (std::is_same_v<T, std::map<std::string, double>>) {
    for (const auto& [k, v] : value) one(v);
  } else if constexpr (std::is_same_v<T, NestedTable>) {
    for (const auto& [k, row] : value)
      for (const auto& [k2, v] : row) check(key + "." + k + "." + k2, v, r);
  }
}

inline void check(const std::string& key, const std::string& value, const OneOf& o) {
  for (const auto& v : o.values)
    if (v == value) return;
  throw InputError("config key '" + key + "': value '" + value + "' is not " + describe(o));
}

template <typename T>
std::string typeName() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
  else if constexpr (std::is_same_v<T, NestedTable>) return "a map of maps of numbers";
  else return "a map of numbers";
}

template <typename T>
T convert(const std::string& key, const nlohmann::json& j) {
  auto bad = [&]() {
    return InputError("config key '" + key + "': value " + j.dump() + " is not " + typeName<T>());
  };
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) throw bad();
    return j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    // A whole number outside T's range is refused as it was given (no wrap-around).
    using Limits = std::numeric_limits<T>;
    auto tooLarge = [&]() {
      std::ostringstream s;
      s << "config key '" << key << "': value " << j.dump() << " does not fit this key's integer "
        << "range [" << +Limits::min() << ", " << +Limits::max() << "]";
      return InputError(s.str());
    };
    auto fits = [](long double v) {
      return v >= static_cast<long double>(Limits::min()) && v <= static_cast<long double>(Limits::max());
    };
    if (j.is_number_unsigned()) {
      const std::uint64_t u = j.get<std::uint64_t>();
      if (!fits(static_cast<long double>(u))) throw tooLarge();
      return static_cast<T>(u);
    }
    if (j.is_number_integer()) {
      const std::int64_t i = j.get<std::int64_t>();
      if (std::is_unsigned_v<T> && i < 0) throw bad();
      if (!fits(static_cast<long double>(i))) throw tooLarge();
      return static_cast<T>(i);
    }
    if (j.is_number_float()) {
      const double d = j.get<double>();
      if (std::isfinite(d) && std::floor(d) == d) {
        if (std::is_unsigned_v<T> && d < 0) throw bad();
        if (!fits(d)) throw tooLarge();
        return static_cast<T>(d);
      }
    }
    throw bad();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) throw bad();
    return j.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (j.is_string()) return j.get<std::string>();
    if (j.is_number() || j.is_boolean()) return j.dump();
    throw bad();
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    if (!j.is_array()) throw bad();
    T out;
    for (const auto& e : j) {
      if (!e.is_number()) throw bad();
      out.push_back(e.get<double>());
    }
    return out;
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    if (!j.is_array()) throw bad();
    T out;
    for (const auto& e : j) {
      if (!e.is_string()) throw bad();
      out.push_back(e.get<std::string>());
    }
    return out;
  } else if constexpr (std::is_same_v<T, NestedTable>) {
    if (!j.is_object()) throw bad();
    T out;
    for (auto it = j.begin(); it != j.end(); ++it)
      out[it.key()] = convert<std::map<std::string, double>>(key + "." + it.key(), *it);
    return out;
  } else {
    static_assert(std::is_same_v<T, std::map<std::string, double>>, "unsupported config type");
    if (!j.is_object()) throw bad();
    T out;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!it->is_number()) throw bad();
      out[it.key()] = it->template get<double>();
    }
    return out;
  }
}

}  // namespace detail

// Reads fields from a JSON object; tracks which keys were used so that unknown keys fail.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string prefix) : j_(j), prefix_(std::move(prefix)) {
    if (!j_.is_object())
      throw InputError("config key '" + (prefix_.empty() ? std::string("<root>") : prefix_) +
                       "': expected a mapping of keys, got " + j_.dump());
  }

  template <typename T, typename C = Any>
  void field(const std::string& name, T& member, const char* /*doc*/, const C& constraint = {}) {
    used_.insert(name);
    auto it = j_.find(name);
    if (it == j_.end()) return;
    const std::string key = detail::join(prefix_, name);
    T value = detail::convert<T>(key, *it);
    detail::check(key, value, constraint);
    member = std::move(value);
  }

  template <typename S>
  void section(const std::string& name, S& sub) {
    used_.insert(name);
    auto it = j_.find(name);
    if (it == j_.end()) return;
    JsonReader r(*it, detail::join(prefix_, name));
    sub.declare(r);
    r.finish();
  }

  // Throws on the first key that no field or section declared.
  void finish() const {
    for (const auto& [k, v] : j_.items())
      if (!used_.count(k))
        throw InputError("config key '" + detail::join(prefix_, k) + "' is unknown");
  }

 private:
  const nlohmann::json& j_;
  std::string prefix_;
  std::set<std::string> used_;
};

// Writes every field (the effective configuration) into a JSON object.
class JsonWriter {
 public:
  nlohmann::json out = nlohmann::json::object();
  template <typename T, typename C = Any>
  void field(const std::string& name, T& member, const char*, const C& = {}) {
    out[name] = member;
  }
  template <typename S>
  void section(const std::string& name, S& sub) {
    JsonWriter w;
    sub.declare(w);
    out[name] = std::move(w.out);
  }
};

// Checks every field's constraint against its current value.
class Validator {
 public:
  explicit Validator(std::string prefix) : prefix_(std::move(prefix)) {}
  template <typename T, typename C = Any>
  void field(const std::string& name, T& member, const char*, const C& constraint = {}) {
    detail::check(detail::join(prefix_, name), member, constraint);
  }
  template <typename S>
  void section(const std::string& name, S& sub) {
    Validator v(detail::join(prefix_, name));
    sub.declare(v);
  }

 private:
  std::string prefix_;
};

// Applies the keys of `j` to `config`; unknown keys and bad values throw InputError.
template <typename C>
void loadConfig(C& config, const nlohmann::json& j, const std::string& prefix = "") {
  JsonReader r(j, prefix);
  config.declare(r);
  r.finish();
}

template <typename C>
nlohmann::json dumpConfig(const C& config) {
  JsonWriter w;
  const_cast<C&>(config).declare(w);
  return w.out;
}

// Called by each component's constructor: throws InputError naming the key on a bad value.
template <typename C>
void validateConfig(const C& config, const std::string& prefix) {
  Validator v(prefix);
  const_cast<C&>(config).declare(v);
}

// Reads a YAML (.yaml/.yml) or JSON file into JSON. Throws InputError naming the file.
nlohmann::json readConfigFile(const std::filesystem::path& path);

// Applies one `--set a.b.c=value` override to `root`. The value is parsed as a YAML scalar or
// flow sequence/map (numbers, booleans, [1, 2], {a: 1}); anything else is a string.
void applyOverride(nlohmann::json& root, const std::string& assignment);

// YAML text of a JSON value, for `dsgx config dump`.
std::string toYaml(const nlohmann::json& j);

}  // namespace dsgx::config
