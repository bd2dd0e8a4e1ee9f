// The comparison plan: one exact command per (scene, planner, seed) plus the exhaustive tour,
// the manifest's round trip, and shell quoting checked against a real shell.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "compare_manifest.h"
#include "compare_pool.h"
#include "compare_test_util.h"
#include "dsgx/core/error.h"

namespace dsgx::app {
namespace {

ComparePlanRequest request() {
  ComparePlanRequest r;
  r.scenes = {"studio", "/data/my scenes/loft.glb"};
  r.planners = {"dsg", "random"};
  r.seeds = 2;
  r.budget_s = {{"studio", 240.0}, {"/data/my scenes/loft.glb", 1800.0}};
  r.profile = compareProfile("quick");
  r.dsgx_exe = "/opt/dsgx/bin/dsgx";
  r.out_dir = "/tmp/cmp";
  r.global_args = {"--config", "/etc/my cfg.yaml", "--set", "planner.tsp.seed=3"};
  return r;
}

TEST(CompareManifest, PlanHasEveryRunWithItsExactCommand) {
  const auto runs = planComparison(request());
  ASSERT_EQ(runs.size(), 2u * (1 + 2 * 2));
  EXPECT_TRUE(runs[0].exhaustive());
  EXPECT_EQ(runs[0].out, "studio/exhaustive/0");
  const std::vector<std::string> head = {"/opt/dsgx/bin/dsgx",
                                         "--set", "sensor.camera.width_px=320",
                                         "--set", "sensor.camera.height_px=240",
                                         "--set", "agent.frame_rate_hz=2",
                                         "--set", "tour.frame_rate_hz=2",
                                         "--config", "/etc/my cfg.yaml",
                                         "--set", "planner.tsp.seed=3"};
  auto expect = head;
  expect.insert(expect.end(), {"map", "--scene", "studio", "--tour", "--seed", "0", "--out",
                               "/tmp/cmp/studio/exhaustive/0"});
  EXPECT_EQ(runs[0].argv, expect);
  // studio: exhaustive, dsg 0, dsg 1, random 0, random 1.
  EXPECT_EQ(runs[2].planner, "dsg");
  EXPECT_EQ(runs[2].seed, 1u);
  expect = head;
  expect.insert(expect.end(), {"explore", "--scene", "studio", "--planner", "dsg", "--seed", "1",
                               "--budget-s", "240", "--out", "/tmp/cmp/studio/dsg/1"});
  EXPECT_EQ(runs[2].argv, expect);
  // A scene file gets its stem as folder; its budget is its own.
  EXPECT_EQ(runs[5].out, "loft/exhaustive/0");
  EXPECT_EQ(runs[9].out, "loft/random/1");
  EXPECT_EQ(runs[9].budget_s, 1800.0);
  EXPECT_EQ(runs[9].profile, "quick");
}

TEST(CompareManifest, RoundTrip) {
  const auto dir = test::freshDir("compare_manifest");
  const auto runs = planComparison(request());
  writeManifest(dir, runs);
  const auto back = readManifest(dir);
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(back[i].toJson(), runs[i].toJson()) << i;
  std::filesystem::remove_all(dir);
}

// A comparison folder copied elsewhere (or planned here and fetched back from a cluster) runs
// into itself: every --out is re-anchored at the folder read, and a run finished under the
// manifest's own command still counts as finished.
TEST(CompareManifest, ACopiedFolderRunsIntoItself) {
  const auto dir = test::freshDir("compare_manifest_copied");
  const auto runs = planComparison(request());  // planned for /tmp/cmp
  writeManifest(dir, runs);
  const auto back = readManifest(dir, "--resume", /*anchor=*/true);
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(back[i].argv.back(), (dir / runs[i].out).string()) << i;
    EXPECT_EQ(back[i].argv[back[i].argv.size() - 2], "--out");
    EXPECT_EQ(back[i].manifest_command, runs[i].commandLine());
    EXPECT_NE(back[i].commandLine(), runs[i].commandLine());
    EXPECT_EQ(back[i].portableCommand(), runs[i].portableCommand());  // wherever the folder is
  }
  // Status files as written since the portable command (any folder of this run counts) and
  // older ones (the manifest's command or the anchored one counts).
  const CompareRun& run = back[1];
  std::filesystem::create_directories(dir / run.out);
  const auto status = [&](const nlohmann::json& j) {
    core::writeFileAtomic(dir / run.out / kRunStatusFile, j.dump());
    return runExitedCleanly(run, dir);
  };
  const auto old = [](const std::string& command) {
    return nlohmann::json{{"exit_code", 0}, {"signal", 0}, {"command", command}};
  };
  EXPECT_TRUE(status(old(runs[1].commandLine())));
  EXPECT_TRUE(status(old(run.commandLine())));
  EXPECT_FALSE(status(old(runs[2].commandLine())));
  CompareRun elsewhere = runs[1].anchoredAt("/somewhere/else");
  nlohmann::json moved = old(elsewhere.commandLine());
  moved["portable_command"] = elsewhere.portableCommand();
  EXPECT_TRUE(status(moved));  // finished in a folder this one was copied from
  moved["portable_command"] = runs[2].portableCommand();
  EXPECT_FALSE(status(moved));
  moved["portable_command"] = run.portableCommand();
  moved["exit_code"] = 2;
  EXPECT_FALSE(status(moved));
  // --collect reads lines as written.
  EXPECT_EQ(readManifest(dir)[1].argv, runs[1].argv);
  // A hand-written line without --out cannot be anchored: its line is named.
  auto j = runs[0].toJson();
  j["argv"] = std::vector<std::string>{"/opt/dsgx/bin/dsgx", "map", "--scene", "studio"};
  core::writeFileAtomic(dir / kManifestFile, j.dump() + "\n");
  try {
    readManifest(dir, "--resume", /*anchor=*/true);
    FAIL() << "a line without --out accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.jsonl:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(CompareManifest, BadManifests) {
  const auto dir = test::freshDir("compare_manifest_bad");
  try {
    readManifest(dir);
    FAIL() << "no manifest accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--collect"), std::string::npos) << e.what();
  }
  const auto good = planComparison(request())[0].toJson().dump();
  core::writeFileAtomic(dir / kManifestFile, good + "\n{\"scene\": \"studio\"}\n");
  try {
    readManifest(dir);
    FAIL() << "bad line accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.jsonl:2"), std::string::npos) << e.what();
  }
  auto escaping = planComparison(request())[0].toJson();
  escaping["out"] = "../../etc";
  core::writeFileAtomic(dir / kManifestFile, escaping.dump() + "\n");
  EXPECT_THROW(readManifest(dir), InputError);
  std::filesystem::remove_all(dir);
}

TEST(CompareManifest, ProfilesAndSceneKeys) {
  EXPECT_EQ(compareProfile("full").budget_s, 1800.0);
  EXPECT_EQ(compareProfile("full").default_seeds, 3u);
  EXPECT_FALSE(compareProfile("quick").budget_s);
  EXPECT_THROW(compareProfile("fast"), InputError);
  EXPECT_EQ(sceneKey("studio"), "studio");
  EXPECT_EQ(sceneKey("scenes/x/loft.glb"), "loft");
}

// The quoted command line, read back by /bin/sh, gives the same arguments.
TEST(CompareManifest, CommandLineSurvivesTheShell) {
  CompareRun run;
  run.argv = {"printf", "%s\\n", "plain", "two words", "it's", "", "$HOME", "a\"b", "*"};
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(run.commandLine().c_str(), "r"), ::pclose);
  ASSERT_TRUE(pipe);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  std::string expect;
  for (std::size_t i = 2; i < run.argv.size(); ++i) expect += run.argv[i] + "\n";
  EXPECT_EQ(out, expect);
}

}  // namespace
}  // namespace dsgx::app
