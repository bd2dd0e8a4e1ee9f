// The logging macros reach the default logger at the level the application sets.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <memory>
#include <sstream>

#include "dsgx/core/error.h"
#include "dsgx/core/log.h"

namespace dsgx::core {
namespace {

// Routes the default logger into a string for one test; restores the previous one after.
class CapturedLog : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_ = spdlog::default_logger();
    previous_level_ = spdlog::get_level();
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out_);
    auto logger = std::make_shared<spdlog::logger>("captured", sink);
    logger->set_pattern("%l %v");
    spdlog::set_default_logger(logger);
  }
  void TearDown() override {
    spdlog::set_default_logger(previous_);
    spdlog::set_level(previous_level_);
  }
  std::ostringstream out_;

 private:
  std::shared_ptr<spdlog::logger> previous_;
  spdlog::level::level_enum previous_level_ = spdlog::level::info;
};

TEST_F(CapturedLog, DebugMessagesAppearOnlyAtDebugLevel) {
  setLogLevel("info");
  DSGX_DEBUG("hidden {}", 1);
  DSGX_INFO("shown {}", 2);
  EXPECT_EQ(out_.str().find("hidden"), std::string::npos);
  EXPECT_NE(out_.str().find("info shown 2"), std::string::npos);

  setLogLevel("debug");
  DSGX_DEBUG("now visible {}", 3);
  EXPECT_NE(out_.str().find("debug now visible 3"), std::string::npos) << out_.str();
}

TEST_F(CapturedLog, ErrorLevelSilencesWarnings) {
  setLogLevel("error");
  DSGX_WARN("quiet");
  DSGX_ERROR("loud");
  EXPECT_EQ(out_.str().find("quiet"), std::string::npos);
  EXPECT_NE(out_.str().find("error loud"), std::string::npos);
}

TEST(LogLevel, UnknownLevelIsAnInputErrorNamingIt) {
  try {
    setLogLevel("chatty");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'chatty'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dsgx::core
