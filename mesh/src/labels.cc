#include "dsgx/mesh/labels.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "dsgx/core/color.h"
#include "dsgx/core/error.h"
#include "dsgx/core/io.h"
#include "dsgx/version.h"

namespace dsgx::mesh {
namespace {

// Order is part of the file formats (class ids); append new classes before `other` only
// together with a format version bump.
constexpr std::array<std::string_view, 52> kClassNames = {
    "wall",        "floor",       "ceiling",    "door",          "window",
    "stairs",      "bed",         "chair",      "sofa",          "table",
    "desk",        "cabinet",     "wardrobe",   "bookshelf",     "shelf",
    "refrigerator", "oven",       "stove",      "microwave",     "dishwasher",
    "washing_machine", "sink",    "counter",    "toilet",        "bathtub",
    "shower",      "tv",          "monitor",    "computer",      "plant",
    "lamp",        "mirror",      "curtain",    "pillow",        "nightstand",
    "dresser",     "stool",       "bench",      "piano",         "fireplace",
    "radiator",    "trash_can",   "box",        "bucket",        "pallet",
    "pallet_jack", "fire_extinguisher", "appliance", "decoration", "rug",
    "column",      "other"};
constexpr std::size_t kStructureCount = 6;  // the first six names

}  // namespace

std::span<const std::string_view> classNames() { return kClassNames; }
std::size_t classCount() { return kClassNames.size(); }

std::string_view className(ClassId id) {
  return id.value < kClassNames.size() ? kClassNames[id.value] : kClassNames.back();
}

std::optional<ClassId> findClass(std::string_view name) {
  for (std::size_t i = 0; i < kClassNames.size(); ++i)
    if (kClassNames[i] == name) return ClassId{static_cast<std::uint16_t>(i)};
  return std::nullopt;
}

ClassId classFromName(std::string_view name) {
  if (auto id = findClass(name)) return *id;
  throw InputError("unknown semantic class '" + std::string(name) + "'");
}

ClassId otherClass() { return ClassId{static_cast<std::uint16_t>(kClassNames.size() - 1)}; }

bool isStructure(ClassId id) { return id.value < kStructureCount; }

std::array<std::uint8_t, 3> classColor(ClassId id) {
  // Golden-angle hues give distinct, stable colours; structure classes are greys.
  static constexpr std::array<std::array<std::uint8_t, 3>, kStructureCount> kStructure = {
      {{200, 200, 200}, {140, 120, 100}, {230, 230, 230}, {160, 90, 40}, {120, 180, 230},
       {110, 110, 110}}};
  if (id.value < kStructureCount) return kStructure[id.value];
  return core::goldenAngleColor(id.value, 0.75, 0.9);
}

LabelMap LabelMap::fromJsonText(std::string_view text, const std::string& source_name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source_name + ": invalid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("rules") || !j["rules"].is_array())
    throw InputError(source_name + ": expected an object with a 'rules' array");
  LabelMap map;
  std::size_t index = 0;
  for (const auto& r : j["rules"]) {
    const std::string where = source_name + ": rules[" + std::to_string(index++) + "]";
    if (!r.is_object() || !r.contains("pattern") || !r.contains("class") ||
        !r["pattern"].is_string() || !r["class"].is_string())
      throw InputError(where + ": expected {\"pattern\": string, \"class\": string}");
    const std::string pattern = r["pattern"].get<std::string>();
    const std::string cls = r["class"].get<std::string>();
    auto id = findClass(cls);
    if (!id) throw InputError(where + ": unknown class '" + cls + "'");
    try {
      map.rules_.push_back(
          {pattern, *id, std::regex(pattern, std::regex::icase | std::regex::ECMAScript)});
    } catch (const std::regex_error& e) {
      throw InputError(where + ": invalid regular expression '" + pattern + "': " + e.what());
    }
  }
  return map;
}

LabelMap LabelMap::fromFile(const std::filesystem::path& path) {
  return fromJsonText(core::readFile(path), path.string());
}

LabelMap LabelMap::bundled() {
  return fromFile(std::filesystem::path(kSourceDir) / "scenes" / "labels.json");
}

std::optional<ClassId> LabelMap::match(std::string_view name) const {
  if (name.empty()) return std::nullopt;
  const std::string s(name);
  for (const auto& rule : rules_)
    if (std::regex_search(s, rule.regex)) return rule.class_id;
  return std::nullopt;
}

std::optional<ClassId> LabelMap::matchAny(std::initializer_list<std::string_view> names) const {
  for (auto n : names)
    if (auto id = match(n)) return id;
  return std::nullopt;
}

std::optional<ClassId> classFromTaggedName(std::string_view name) {
  const auto bar = name.find('|');
  if (bar == std::string_view::npos) return std::nullopt;
  return findClass(name.substr(0, bar));
}

std::string taggedName(ClassId id, std::string_view source_name) {
  return std::string(className(id)) + "|" + std::string(source_name);
}

}  // namespace dsgx::mesh
