// `dsgx compare` end to end on the studio at a tiny budget: the real binary runs the
// exhaustive tour and two planners as separate processes, then the table and plot are checked
// for form; `--collect` after removing one run's outputs shows that run as failed and
// `--resume` runs only that one again; bad input
// exits 2 naming the option.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <memory>

#include "compare_manifest.h"
#include "compare_table.h"
#include "compare_test_util.h"

#ifndef DSGX_BIN
#error "DSGX_BIN (the dsgx binary) must be defined by CMake"
#endif

namespace dsgx::app {
namespace {

struct Result {
  int exit_code = -1;
  std::string output;
};

Result dsgx(const std::string& args) {
  const std::string cmd = shellQuote(DSGX_BIN) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  Result r;
  if (!pipe) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(CompareCommand, BadInputExitsTwoNamingTheOption) {
  const auto dir = test::freshDir("compare_cli_bad");
  const std::string out = " --out " + shellQuote(dir.string());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"compare --plan --scenes nowhere" + out, "--scenes"},
      {"compare --plan --planners dsg,teleport" + out, "--planners"},
      {"compare --plan --seeds 0" + out, "--seeds"},
      {"compare --plan --budget-s 0" + out, "--budget-s"},
      {"compare --plan --budget-s -5" + out, "--budget-s"},
      {"compare --plan --jobs 0" + out, "--jobs"},
      {"compare --plan --profile fast" + out, "--profile"},
      {"compare --plan --scenes studio,studio" + out, "--scenes"},
      {"compare --collect " + shellQuote(dir.string()), "--collect"},
      {"compare --resume " + shellQuote(dir.string()), "--resume"},
      {"compare --resume " + shellQuote(dir.string()) + " --scenes studio", "--resume"},
      {"--set sensor.camera.width_px=0 compare --plan" + out, "width_px"}};
  for (const auto& [args, option] : cases) {
    const Result r = dsgx(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / kManifestFile));
  std::filesystem::remove_all(dir);
}

TEST(CompareCommand, PlanWritesTheManifestOnly) {
  const auto dir = test::freshDir("compare_cli_plan");
  const Result r = dsgx("--set planner.tsp.seed=7 compare --plan --scenes studio,apartment_2bed "
                        "--planners dsg --seeds 2 --profile full --out " + shellQuote(dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto runs = readManifest(dir);
  ASSERT_EQ(runs.size(), 2u * (1 + 2));
  EXPECT_EQ(runs[1].budget_s, 1800.0);  // the full profile's budget on every scene
  EXPECT_EQ(runs[1].profile, "full");
  EXPECT_NE(runs[1].commandLine().find("--set planner.tsp.seed=7 explore --scene studio --planner "
                                       "dsg --seed 0 --budget-s 1800 --out " + dir.string() + "/studio/dsg/0"),
            std::string::npos) << runs[1].commandLine();
  EXPECT_FALSE(std::filesystem::exists(dir / "studio"));  // nothing ran
  const Result quick = dsgx("compare --plan --scenes apartment_2bed --planners dsg --out " +
                            shellQuote(dir.string()));
  ASSERT_EQ(quick.exit_code, 0) << quick.output;
  EXPECT_EQ(readManifest(dir)[1].budget_s, 600.0);  // the scene's own budget (scenes/index.json)
  std::filesystem::remove_all(dir);
}

TEST(CompareCommand, StudioTwoPlannersTinyBudget) {
  const auto dir = test::freshDir("compare_cli_run");
  std::string planners = "dsg,random";
  if (dsgx("compare --plan --planners random --out " + shellQuote(dir.string())).exit_code != 0) {
    planners = "dsg";  // the random baseline is not registered in this build
    std::cerr << "note: no 'random' planner registered; comparing dsg with the exhaustive tour\n";
  }
  const Result r = dsgx("compare --scenes studio --planners " + planners +
                        " --budget-s 15 --seeds 1 --jobs 2 --profile quick --out " +
                        shellQuote(dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto runs = readManifest(dir);
  const std::size_t n_planners = planners == "dsg" ? 1 : 2;
  ASSERT_EQ(runs.size(), 1 + n_planners);
  for (const auto& run : runs) {
    EXPECT_TRUE(std::filesystem::exists(dir / run.out / "log.txt")) << run.out;
    const RunResult res = readRunResult(dir, run);
    EXPECT_TRUE(res.ok) << run.out << ": " << res.reason;
    EXPECT_EQ(res.summary.value("scene", ""), "studio");
    if (!run.exhaustive()) EXPECT_LE(res.summary.value("sim_time_s", 1e9), 15.0 + 1.0);
  }
  const auto j = nlohmann::json::parse(core::readFile(dir / "table.json"));
  EXPECT_EQ(j["profile"], "quick");
  ASSERT_EQ(j["scenes"].size(), 1u);
  const auto& s = j["scenes"][0];
  EXPECT_EQ(s["columns"][0], kExhaustiveColumn);
  EXPECT_EQ(s["columns"][1], "dsg");
  EXPECT_EQ(s["columns"].size(), 1 + n_planners);
  EXPECT_EQ(s["budget_s"], 15.0);
  ASSERT_EQ(s["rows"].size(), tableRows().size());
  for (const auto& row : s["rows"])
    for (const auto& [column, cell] : row["cells"].items()) {
      if (cell["not_applicable"].get<bool>()) continue;
      if (!row["key"].get<std::string>().ends_with("_error_m") &&
          row["key"] != "places.mean_shortest_path_m") {
        EXPECT_EQ(cell["n"], 1) << row["metric"] << " " << column;
      }
      EXPECT_TRUE(cell["failed"].empty()) << row["metric"] << " " << column;
    }
  const std::string md = core::readFile(dir / "table.md");
  EXPECT_NE(md.find("## studio (budget 15 s simulated, seeds 0)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Layer | Metric | exhaustive | dsg |"), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "studio" / "coverage.png"));

  // --collect again after losing one run's metrics: that run is failed, the rest stay.
  std::filesystem::remove(dir / runs[1].out / "metrics.json");
  const Result c = dsgx("compare --collect " + shellQuote(dir.string()));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto j2 = nlohmann::json::parse(core::readFile(dir / "table.json"));
  const auto& cell = j2["scenes"][0]["rows"][0]["cells"]["dsg"];
  EXPECT_TRUE(cell["mean"].is_null());
  EXPECT_EQ(cell["failed"][0]["reason"], "no metrics.json");
  EXPECT_FALSE(j2["scenes"][0]["rows"][0]["cells"][kExhaustiveColumn]["mean"].is_null());
  EXPECT_NE(core::readFile(dir / "table.md").find("failed (no metrics.json)"), std::string::npos);

  // --resume runs that one again (its outputs do not read back) and leaves the others as they
  // were; the table is whole again.
  const auto status_time = [&](const CompareRun& run) {
    return std::filesystem::last_write_time(dir / run.out / "run_status.json");
  };
  std::vector<std::filesystem::file_time_type> before;
  for (const auto& run : runs) before.push_back(status_time(run));
  const Result resumed = dsgx("compare --resume " + shellQuote(dir.string()) + " --jobs 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("1 of " + std::to_string(runs.size()) + " runs left"),
            std::string::npos) << resumed.output;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i == 1) EXPECT_NE(status_time(runs[i]), before[i]) << runs[i].out;
    else EXPECT_EQ(status_time(runs[i]), before[i]) << runs[i].out;
    EXPECT_TRUE(readRunResult(dir, runs[i]).ok) << runs[i].out;
  }
  const auto j3 = nlohmann::json::parse(core::readFile(dir / "table.json"));
  EXPECT_TRUE(j3["scenes"][0]["rows"][0]["cells"]["dsg"]["failed"].empty());
  // Nothing left: a second --resume runs nothing.
  const Result again = dsgx("compare --resume " + shellQuote(dir.string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 of "), std::string::npos) << again.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::app
