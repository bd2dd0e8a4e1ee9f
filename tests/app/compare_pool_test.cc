// The local process pool: exit codes, signals, launch failures, logs, the jobs limit and
// interruption, with /bin/sh commands as the runs.
#include <gtest/gtest.h>

#include <chrono>

#include "compare_pool.h"
#include "compare_test_util.h"

namespace dsgx::app {
namespace {

CompareRun shRun(const std::string& name, const std::string& script) {
  CompareRun r = test::fixtureRun("s", name, 0);
  r.argv = {"/bin/sh", "-c", script};
  return r;
}

TEST(ComparePool, ExitsLogsAndStatus) {
  const auto dir = test::freshDir("compare_pool");
  std::vector<CompareRun> runs = {shRun("ok", "echo to-stdout; echo to-stderr >&2"),
                                  shRun("three", "exit 3"),
                                  shRun("killed", "kill -TERM $$"),
                                  shRun("missing", "")};
  runs[3].argv = {"/nonexistent/dsgx"};
  // A stale output of an earlier comparison is removed before the run.
  core::writeFileAtomic(dir / runs[0].out / "metrics.json", "{}");
  std::size_t progress_calls = 0;
  PoolOptions opt;
  opt.jobs = 2;
  opt.on_progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(done, ++progress_calls);
    EXPECT_EQ(total, runs.size());
  };
  const auto exits = runProcessPool(runs, dir, opt);
  ASSERT_EQ(exits.size(), 4u);
  EXPECT_EQ(progress_calls, 4u);
  EXPECT_EQ(exits[0].exit_code, 0);
  EXPECT_EQ(exits[1].exit_code, 3);
  EXPECT_EQ(exits[2].signal, 15);
  EXPECT_FALSE(exits[3].launched);
  EXPECT_NE(exits[3].error.find("/nonexistent/dsgx"), std::string::npos) << exits[3].error;
  const std::string log = core::readFile(dir / runs[0].out / kRunLogFile);
  EXPECT_NE(log.find("to-stdout"), std::string::npos);
  EXPECT_NE(log.find("to-stderr"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / runs[0].out / "metrics.json"));
  const auto status = nlohmann::json::parse(core::readFile(dir / runs[1].out / kRunStatusFile));
  EXPECT_EQ(status["exit_code"], 3);
  EXPECT_EQ(status["command"], "/bin/sh -c 'exit 3'");
  std::filesystem::remove_all(dir);
}

TEST(ComparePool, AtMostJobsAtOnce) {
  const auto dir = test::freshDir("compare_pool_jobs");
  std::vector<CompareRun> runs;
  for (int i = 0; i < 4; ++i) runs.push_back(shRun("r" + std::to_string(i), "sleep 0.3"));
  PoolOptions opt;
  opt.jobs = 2;
  const auto t0 = std::chrono::steady_clock::now();
  runProcessPool(runs, dir, opt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.6);  // two waves of two
  std::filesystem::remove_all(dir);
}

TEST(ComparePool, InterruptStopsRunningAndPending) {
  const auto dir = test::freshDir("compare_pool_interrupt");
  std::vector<CompareRun> runs;
  for (int i = 0; i < 3; ++i) runs.push_back(shRun("r" + std::to_string(i), "exec sleep 20"));
  PoolOptions opt;
  opt.jobs = 1;
  const auto t0 = std::chrono::steady_clock::now();
  opt.interrupted = [&] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(300); };
  const auto exits = runProcessPool(runs, dir, opt);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(exits[0].signal, 2);  // SIGINT
  EXPECT_FALSE(exits[1].launched);
  EXPECT_EQ(exits[2].error, "not started (interrupted)");
  const auto status = nlohmann::json::parse(core::readFile(dir / runs[2].out / kRunStatusFile));
  EXPECT_EQ(status["error"], "not started (interrupted)");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::app
