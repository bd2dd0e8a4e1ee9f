// Replay on a prefix of MIT (≤ 150 nodes) and its outputs.
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dsgx/spectral/graph_io.h"
#include "dsgx/spectral/replay.h"
#include "dsgx/spectral/replay_report.h"
#include "test_support.h"

namespace dsgx::spectral {
namespace {

namespace fs = std::filesystem;

TEST(Replay, MitPrefix) {
  DSGX_REQUIRE_SHARED(test::posegraph("MIT.g2o"));
  const PoseGraph g = readPoseGraph(test::posegraph("MIT.g2o"));
  ReplayConfig config;
  config.max_nodes = 120;
  config.dense_stride = 40;
  const ReplayResult r = replay(g, config);
  ASSERT_EQ(r.steps.size(), 119u);
  EXPECT_EQ(r.summary.nodes, 120u);
  EXPECT_EQ(r.summary.dense_steps, 3u);  // steps 40, 80 and the last one
  EXPECT_LT(r.summary.t.median_error_pct, 1e-8);
  EXPECT_LT(r.summary.max_sparse_dense_rel_diff, 1e-5);
  ASSERT_TRUE(r.summary.time_reduction.has_value());
  for (const ReplayStep& s : r.steps) {
    EXPECT_TRUE(std::isfinite(s.laplacian.d)) << s.step;
    EXPECT_TRUE(std::isfinite(s.fim_sparse.e)) << s.step;
    // Ẽ(L_γ) bounds Ẽ(Y) from above (eq. 4.35), up to the Lanczos tolerance.
    EXPECT_GE(s.laplacian.e_tilde * (1 + 1e-8), s.fim_sparse.e_tilde) << s.step;
  }
  // A prefix replay equals the first steps of a longer one (poses from the full graph).
  config.max_nodes = 30;
  config.dense_stride = 0;
  const ReplayResult shorter = replay(g, config);
  for (std::size_t i = 0; i < shorter.steps.size(); ++i)
    EXPECT_DOUBLE_EQ(shorter.steps[i].fim_sparse.d, r.steps[i].fim_sparse.d);
  EXPECT_FALSE(shorter.summary.time_reduction.has_value());
}

TEST(Replay, WritesOutputs) {
  const PoseGraph g = test::randomGraph(PoseKind::kSE2, 40, 8, 5);
  ReplayConfig config;
  config.dense_stride = 10;
  config.optimize = false;
  const ReplayResult r = replay(g, config);
  const fs::path dir = fs::temp_directory_path() /
                       ("dsgx_spectral_replay_" + std::to_string(std::random_device{}()));
  writeReplayOutputs(r, dir, "random");
  std::ifstream csv(dir / "steps.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("step,nodes,edges,T_laplacian", 0), 0u) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, r.steps.size());
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  for (const char* key : {"T", "D", "E", "Etilde"})
    EXPECT_TRUE(s["criteria"][key].contains("median_error_pct")) << key;
  EXPECT_EQ(s["nodes"], 40);
  EXPECT_TRUE(s["time_reduction"].is_number());
  // CPU times: the sums of the steps', and their ratio.
  double cpu_l = 0.0, cpu_f = 0.0;
  for (const ReplayStep& st : r.steps) {
    EXPECT_GE(st.cpu_laplacian_s, 0.0);
    cpu_l += st.cpu_laplacian_s;
    cpu_f += st.cpu_fim_sparse_s;
  }
  EXPECT_DOUBLE_EQ(s["cpu_laplacian_s"].get<double>(), cpu_l);
  EXPECT_DOUBLE_EQ(s["cpu_fim_sparse_s"].get<double>(), cpu_f);
  ASSERT_GT(cpu_l, 0.0);
  EXPECT_NEAR(s["sparse_over_laplacian_cpu"].get<double>(), cpu_f / cpu_l, 1e-12 * cpu_f / cpu_l);
  std::ifstream png(dir / "criteria.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  for (const auto& entry : fs::directory_iterator(dir))  // no temp files left behind
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::spectral
