// Bad input at the command line: every case exits with code 2, names the file, line or key and
// what is wrong, and leaves no output file behind. Runs the built `dsgx` binary on small
// malformed files written here.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(DSGX_BIN) + " " + args + " 2>&1";
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dsgx_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void expectError(const std::string& args, const std::string& must_contain) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(must_contain), std::string::npos)
        << args << ": expected '" << must_contain << "' in\n" << r.output;
  }
  fs::path dir_;
};

TEST_F(CliErrors, MeshFiles) {
  const std::string nan = write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 1 0\nf 1 2 3\nf 2 3 4\n");
  expectError("scene info " + nan, "non-finite");
  const std::string bad = write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  expectError("scene info " + bad, "bad.obj");
  expectError("scene info " + path("missing.obj"), "does not exist");
  const std::string truncated = write("truncated.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"
                                                       "property float x\n");
  expectError("scene info " + truncated, "truncated.ply");
}

TEST_F(CliErrors, CorruptJsonAndG2oNameTheFileAndPlace) {
  const std::string json = write("corrupt.json", "{\"nodes\": [1,2");
  const std::string out = path("metrics.json");
  expectError("eval --scene studio --dsg " + json + " --out " + out, "corrupt.json");
  EXPECT_FALSE(fs::exists(out)) << "half-written output";
  const std::string g2o = write("bad.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                                           "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 x\n");
  expectError("spectral criteria " + g2o, "bad.g2o:3");
  const std::string dangling = write("dangling.g2o", "VERTEX_SE2 0 0 0 0\n"
                                                     "EDGE_SE2 0 5 1 0 0 1 0 0 1 0 1\n");
  expectError("spectral criteria " + dangling, "dangling.g2o:2");
  // Cut before its edges (vertices first, as g2o files are): no edge, not NaN criteria.
  const std::string cut = write("cut.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                                           "VERTEX_SE2 2 2 0 0\n");
  expectError("spectral criteria " + cut, "cut.g2o: 3 nodes and no edge");
  const std::string split = write("split.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                                               "VERTEX_SE2 7 2 0 0\nVERTEX_SE2 8 3 0 0\n"
                                               "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                                               "EDGE_SE2 7 8 1 0 0 1 0 0 1 0 1\n");
  expectError("spectral criteria " + split, "vertex 7 is not reachable from vertex 0");
  expectError("spectral replay " + split + " --out " + path("replay"), "2 components");
  EXPECT_FALSE(fs::exists(path("replay") + "/summary.json"));
  const std::string tum = write("bad.tum", "0 0 0 0 0 0 0 1\n1 a 0 0\n");
  expectError("map --scene studio --trajectory " + tum + " --out " + path("map"), "bad.tum:2");
  EXPECT_FALSE(fs::exists(path("map") + "/dsg.json"));
}

TEST_F(CliErrors, BadOptionsAndConfigValuesNameTheKey) {
  expectError("--set planner.utility.w_trajectory=-1 explore --out " + path("o"),
              "planner.utility.w_trajectory");
  expectError("--set sensor.no_such_key=1 explore --out " + path("o"), "sensor.no_such_key");
  expectError("explore --budget-s 0 --out " + path("o"), "--budget-s");
  expectError("explore --planner no-such-planner --out " + path("o"), "no-such-planner");
  expectError("explore --scene no_such_scene --out " + path("o"), "no_such_scene");
  // The dsg planner's default fallback takes its candidates from the DSG's frontier nodes.
  expectError("--set dsg.frontiers.enable=false explore --out " + path("o"), "dsg.frontiers.enable");
  expectError("--set dsg.frontiers.max_cluster_voxels=1 explore --out " + path("o"),
              "dsg.frontiers.max_cluster_voxels");
  // An --out that is a file (or lies under one) fails before the run, not after minutes of it.
  const std::string file = write("a_file", "not a folder\n");
  expectError("explore --out " + file, "exists and is not a folder");
  expectError("map --tour --out " + file + "/sub", "is not a folder");
  expectError("scene generate office --area-m2 -5 --out " + path("g"), "generator.area_m2");
  expectError("scene generate office --seed -1 --out " + path("g"), "--seed");
  EXPECT_FALSE(fs::exists(path("g")));
  // Keys the app derives from another section are refused, naming that section.
  expectError("--set planner.viewpoints.max_range_m=8 explore --out " + path("o"),
              "sensor.camera.max_range_m");
  expectError("--set planner.clearance.robot_radius_m=0.5 config dump", "ground-truth robot");
  const std::string cfg = write("bad.yaml", "planner:\n  max_viewpoints: many\n");
  expectError("--config " + cfg + " explore --out " + path("o"), "planner.max_viewpoints");
  EXPECT_FALSE(fs::exists(path("o") + "/dsg.json"));
}

}  // namespace
