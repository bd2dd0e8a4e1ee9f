#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dsgx/core/config.h"
#include "dsgx/core/io.h"

namespace dsgx {
namespace {

struct InnerConfig {
  int count = 3;
  std::vector<double> weights = {1.0, 2.0};
  template <class V>
  void declare(V& v) {
    v.field("count", count, "how many", config::Range{0, 10});
    v.field("weights", weights, "weights", config::Range{0.0, 5.0});
  }
};

struct TestConfig {
  double voxel_size_m = 0.1;
  std::string mode = "map";
  bool enabled = true;
  std::uint64_t seed = 7;
  std::map<std::string, double> class_weights = {};
  InnerConfig inner;
  template <class V>
  void declare(V& v) {
    v.field("voxel_size_m", voxel_size_m, "voxel", config::Range{0.01, 1.0});
    v.field("mode", mode, "mode", config::OneOf{{"map", "ground_truth"}});
    v.field("enabled", enabled, "on/off");
    v.field("seed", seed, "seed");
    v.field("class_weights", class_weights, "per class", config::Range{0.0, 100.0});
    v.section("inner", inner);
  }
};

std::filesystem::path tempFile(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "dsgx_test_config";
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsRoundTripThroughJson) {
  TestConfig c;
  auto j = config::dumpConfig(c);
  EXPECT_DOUBLE_EQ(j["voxel_size_m"].get<double>(), 0.1);
  EXPECT_EQ(j["inner"]["count"].get<int>(), 3);
  TestConfig d;
  d.voxel_size_m = 0.5;
  config::loadConfig(d, j);
  EXPECT_DOUBLE_EQ(d.voxel_size_m, 0.1);
}

TEST(Config, ReadsYamlFileWithNestedSection) {
  auto p = tempFile("a.yaml", "voxel_size_m: 0.2\nmode: ground_truth\ninner:\n  count: 5\n"
                              "  weights: [0.5, 1.5]\nclass_weights: {chair: 2.0}\n");
  TestConfig c;
  config::loadConfig(c, config::readConfigFile(p));
  EXPECT_DOUBLE_EQ(c.voxel_size_m, 0.2);
  EXPECT_EQ(c.mode, "ground_truth");
  EXPECT_EQ(c.inner.count, 5);
  ASSERT_EQ(c.inner.weights.size(), 2u);
  EXPECT_DOUBLE_EQ(c.inner.weights[1], 1.5);
  EXPECT_DOUBLE_EQ(c.class_weights.at("chair"), 2.0);
}

TEST(Config, UnknownKeyIsNamed) {
  TestConfig c;
  auto msg = errorOf([&] { config::loadConfig(c, nlohmann::json{{"inner", {{"cuont", 2}}}}); });
  EXPECT_NE(msg.find("inner.cuont"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  TestConfig c;
  auto msg = errorOf([&] { config::loadConfig(c, nlohmann::json{{"voxel_size_m", 3.0}}); });
  EXPECT_NE(msg.find("voxel_size_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.01, 1]"), std::string::npos) << msg;
  EXPECT_DOUBLE_EQ(c.voxel_size_m, 0.1) << "a rejected value must not be applied";
}

// A whole number too large for the key's integer type is refused as given, never wrapped.
TEST(Config, IntegersOutsideTheTypeAreNamedAsGiven) {
  TestConfig c;
  for (const nlohmann::json& v : {nlohmann::json(1e12), nlohmann::json(1000000000000LL),
                                  nlohmann::json(-3000000000LL)}) {
    const auto msg = errorOf([&] { config::loadConfig(c, nlohmann::json{{"inner", {{"count", v}}}}); });
    EXPECT_NE(msg.find("inner.count"), std::string::npos) << msg;
    EXPECT_NE(msg.find(v.dump()), std::string::npos) << msg;
    EXPECT_NE(msg.find("does not fit"), std::string::npos) << msg;
  }
  EXPECT_EQ(c.inner.count, 3) << "a rejected value must not be applied";
  // Unsigned: a negative float is a wrong value, 2^63 fits, 1e30 does not.
  EXPECT_NE(errorOf([&] { config::loadConfig(c, nlohmann::json{{"seed", -2.0}}); }).find("seed"),
            std::string::npos);
  config::loadConfig(c, nlohmann::json{{"seed", 9223372036854775808ULL}});
  EXPECT_EQ(c.seed, 9223372036854775808ULL);
  EXPECT_NE(errorOf([&] { config::loadConfig(c, nlohmann::json{{"seed", 1e30}}); }).find("does not fit"),
            std::string::npos);
}

TEST(Config, WrongTypeAndBadEnumAreErrors) {
  TestConfig c;
  EXPECT_NE(errorOf([&] { config::loadConfig(c, nlohmann::json{{"enabled", "maybe"}}); })
                .find("enabled"),
            std::string::npos);
  auto msg = errorOf([&] { config::loadConfig(c, nlohmann::json{{"mode", "teleport"}}); });
  EXPECT_NE(msg.find("one of {map, ground_truth}"), std::string::npos) << msg;
  EXPECT_NE(errorOf([&] { config::loadConfig(c, nlohmann::json{{"seed", -1}}); }).find("seed"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              config::loadConfig(c, nlohmann::json{{"inner", {{"weights", {1.0, 9.0}}}}});
            }).find("inner.weights"),
            std::string::npos);
}

TEST(Config, OverridesParseScalarsAndLists) {
  nlohmann::json doc = config::dumpConfig(TestConfig{});
  config::applyOverride(doc, "inner.count=8");
  config::applyOverride(doc, "mode=ground_truth");
  config::applyOverride(doc, "enabled=false");
  config::applyOverride(doc, "inner.weights=[0.25, 0.75]");
  TestConfig c;
  config::loadConfig(c, doc);
  EXPECT_EQ(c.inner.count, 8);
  EXPECT_EQ(c.mode, "ground_truth");
  EXPECT_FALSE(c.enabled);
  EXPECT_DOUBLE_EQ(c.inner.weights[0], 0.25);
  EXPECT_NE(errorOf([&] { config::applyOverride(doc, "novalue"); }).find("key=value"),
            std::string::npos);
}

TEST(Config, ValidatorRejectsBadMembers) {
  TestConfig c;
  c.inner.count = 11;
  auto msg = errorOf([&] { config::validateConfig(c, "places"); });
  EXPECT_NE(msg.find("places.inner.count"), std::string::npos) << msg;
}

TEST(Config, BadFilesNameTheFileAndLine) {
  auto bad_yaml = tempFile("bad.yaml", "a: 1\nb: [1, 2\n");
  auto msg = errorOf([&] { config::readConfigFile(bad_yaml); });
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line"), std::string::npos) << msg;
  auto bad_json = tempFile("bad.json", "{\"a\": }");
  EXPECT_NE(errorOf([&] { config::readConfigFile(bad_json); }).find("bad.json"), std::string::npos);
  EXPECT_NE(errorOf([&] { config::readConfigFile("/nonexistent/x.yaml"); }).find("does not exist"),
            std::string::npos);
  auto txt = tempFile("c.txt", "a: 1");
  EXPECT_NE(errorOf([&] { config::readConfigFile(txt); }).find(".yaml"), std::string::npos);
}

TEST(Config, YamlDumpParsesBack) {
  TestConfig c;
  c.class_weights["fire_extinguisher"] = 4.0;
  const std::string yaml = config::toYaml(config::dumpConfig(c));
  auto p = tempFile("dump.yaml", yaml);
  TestConfig d;
  config::loadConfig(d, config::readConfigFile(p));
  EXPECT_EQ(config::dumpConfig(d), config::dumpConfig(c)) << yaml;
}

}  // namespace
}  // namespace dsgx
