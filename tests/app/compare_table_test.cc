// The comparison table from hand-written run folders: mean ± sample std over seeds, the best
// planner of each row in bold, failed runs shown with their reason, the exhaustive column
// unranked.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "compare_table.h"
#include "compare_test_util.h"

namespace dsgx::app {
namespace {

using test::fixtureMetrics;
using test::fixtureRun;
using test::fixtureSummary;
using test::writeRunFolder;

std::size_t rowIndex(const std::string& label) {
  for (std::size_t i = 0; i < tableRows().size(); ++i)
    if (tableRows()[i].label == label) return i;
  ADD_FAILURE() << "no row " << label;
  return 0;
}

std::size_t columnIndex(const SceneTable& t, const std::string& name) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), name);
  EXPECT_NE(it, t.columns.end()) << name;
  return static_cast<std::size_t>(it - t.columns.begin());
}

class CompareTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshDir("compare_table");
    // exhaustive: one run; "a": three seeds; "b": one good seed, one without outputs, one that
    // exited 1; "c": every seed failed.
    add(fixtureRun("studio", kExhaustiveColumn, 0), fixtureMetrics(1.0, 0.05), fixtureSummary(0, "tour_completed"));
    add(fixtureRun("studio", "a", 0), fixtureMetrics(0.5, 0.1), fixtureSummary(10));
    add(fixtureRun("studio", "a", 1), fixtureMetrics(0.7, 0.2), fixtureSummary(20));
    add(fixtureRun("studio", "a", 2), fixtureMetrics(0.9, 0.3), fixtureSummary(30));
    add(fixtureRun("studio", "b", 0), fixtureMetrics(0.8, 0.15), fixtureSummary(40));
    addMissing(fixtureRun("studio", "b", 1), 0, "");
    addMissing(fixtureRun("studio", "b", 2), 1, "some output\n[error] --scene: boom\n");
    addMissing(fixtureRun("studio", "c", 0), 0, "");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void add(const CompareRun& r, const nlohmann::json& m, const nlohmann::json& s) {
    writeRunFolder(dir_, r, &m, &s);
    runs_.push_back(r);
  }
  void addMissing(const CompareRun& r, int code, const std::string& log) {
    writeRunFolder(dir_, r, nullptr, nullptr, code, log);
    runs_.push_back(r);
  }
  ComparisonTable build() {
    std::vector<RunResult> results;
    for (const auto& r : runs_) results.push_back(readRunResult(dir_, r));
    return buildComparisonTable(results);
  }

  std::filesystem::path dir_;
  std::vector<CompareRun> runs_;
};

TEST_F(CompareTableTest, FailureReasons) {
  EXPECT_TRUE(readRunResult(dir_, runs_[1]).ok);
  const RunResult missing = readRunResult(dir_, runs_[5]);
  EXPECT_FALSE(missing.ok);
  EXPECT_EQ(missing.reason, "no metrics.json");
  const RunResult crashed = readRunResult(dir_, runs_[6]);
  EXPECT_FALSE(crashed.ok);
  EXPECT_EQ(crashed.reason, "exit code 1: [error] --scene: boom");
  // An interrupted run wrote its outputs but is not a finished one.
  const CompareRun r = fixtureRun("studio", "d", 0);
  const auto m = fixtureMetrics(0.5, 0.1);
  const auto s = fixtureSummary(1, "interrupted");
  writeRunFolder(dir_, r, &m, &s);
  EXPECT_EQ(readRunResult(dir_, r).reason, "interrupted");
}

TEST_F(CompareTableTest, MeanStdBestAndFailures) {
  const ComparisonTable table = build();
  ASSERT_EQ(table.scenes.size(), 1u);
  const SceneTable& t = table.scenes[0];
  EXPECT_EQ(t.columns, (std::vector<std::string>{kExhaustiveColumn, "a", "b", "c"}));
  EXPECT_EQ(t.seeds, (std::vector<std::uint64_t>{0, 1, 2}));
  const std::size_t precision = rowIndex("Node precision");
  const TableCell& a = t.cells[precision][columnIndex(t, "a")];
  ASSERT_TRUE(a.mean && a.stddev);
  EXPECT_NEAR(*a.mean, 0.7, 1e-12);
  EXPECT_NEAR(*a.stddev, 0.2, 1e-12);  // sample std of 0.5, 0.7, 0.9
  EXPECT_EQ(a.text, "70.0 ± 20.0%");
  const TableCell& b = t.cells[precision][columnIndex(t, "b")];
  EXPECT_EQ(b.values.size(), 1u);
  EXPECT_EQ(b.runs, 3u);
  EXPECT_EQ(b.failed.size(), 2u);
  EXPECT_EQ(b.text, "80.0% (2 of 3 failed: no metrics.json; exit code 1: [error] --scene: boom)");
  const TableCell& c = t.cells[precision][columnIndex(t, "c")];
  EXPECT_FALSE(c.mean);
  EXPECT_EQ(c.text, "failed (no metrics.json)");
  // Higher precision is better: b (0.8) beats a (0.7); the exhaustive 1.0 is not ranked.
  EXPECT_TRUE(b.best);
  EXPECT_FALSE(a.best);
  EXPECT_FALSE(t.cells[precision][columnIndex(t, "exhaustive")].best);
  // Lower error is better: b 0.15 beats a's mean 0.2.
  const std::size_t error = rowIndex("Average error (m)");
  EXPECT_TRUE(t.cells[error][columnIndex(t, "b")].best);
  EXPECT_FALSE(t.cells[error][columnIndex(t, "a")].best);
  EXPECT_EQ(t.cells[error][columnIndex(t, "a")].text, "0.200 ± 0.100");
  // Lower decision time: a's mean 20 beats b's 40; the exhaustive tour has none.
  const std::size_t decision = rowIndex("Decision CPU time (s)");
  EXPECT_TRUE(t.cells[decision][columnIndex(t, "a")].best);
  EXPECT_EQ(t.cells[decision][columnIndex(t, "exhaustive")].text, "–");
  // Equal values tie: both bold. Counts are not ranked.
  const std::size_t coverage = rowIndex("Node coverage");
  EXPECT_TRUE(t.cells[coverage][columnIndex(t, "a")].best);
  EXPECT_TRUE(t.cells[coverage][columnIndex(t, "b")].best);
  EXPECT_FALSE(t.cells[rowIndex("Number of places")][columnIndex(t, "a")].best);
}

TEST_F(CompareTableTest, ErrorWithoutMatchesIsNotCounted) {
  const CompareRun r = fixtureRun("studio", "a", 3);
  add(r, fixtureMetrics(0.7, 0.0, /*objects_matched=*/0), fixtureSummary(20));
  const ComparisonTable table = build();
  const SceneTable& t = table.scenes[0];
  const TableCell& err = t.cells[rowIndex("Average error (m)")][columnIndex(t, "a")];
  EXPECT_EQ(err.values.size(), 3u);  // the seed without matches has no centroid error
  EXPECT_NEAR(*err.mean, 0.2, 1e-12);
  EXPECT_EQ(t.cells[rowIndex("Node precision")][columnIndex(t, "a")].values.size(), 4u);
}

TEST_F(CompareTableTest, MarkdownAndJson) {
  const ComparisonTable table = build();
  writeComparisonTable(dir_, table);
  const std::string md = core::readFile(dir_ / "table.md");
  EXPECT_NE(md.find("Profile **quick**"), std::string::npos);
  EXPECT_NE(md.find("## studio (budget 60 s simulated, seeds 0, 1, 2)"), std::string::npos);
  EXPECT_NE(md.find("| Layer | Metric | exhaustive | a | b | c |"), std::string::npos);
  EXPECT_NE(md.find("| Rooms layer | Node precision | 100.0% | 70.0 ± 20.0% | **80.0% (2 of 3 failed"),
            std::string::npos);
  // One line per row of the table, each with as many cells as columns.
  std::size_t rows = 0;
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line) && line.rfind("| Layer | Metric |", 0) != 0) {}
  std::getline(in, line);  // |---|
  while (std::getline(in, line) && !line.empty()) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 7) << line;
  }
  EXPECT_EQ(rows, tableRows().size());
  const auto j = nlohmann::json::parse(core::readFile(dir_ / "table.json"));
  ASSERT_EQ(j["scenes"].size(), 1u);
  const auto& s = j["scenes"][0];
  EXPECT_EQ(s["rows"].size(), tableRows().size());
  const auto& cell = s["rows"][0]["cells"]["a"];
  EXPECT_EQ(s["rows"][0]["key"], "rooms.precision");
  EXPECT_EQ(s["rows"][0]["better"], "higher");
  EXPECT_NEAR(cell["mean"].get<double>(), 0.7, 1e-12);
  EXPECT_NEAR(cell["std"].get<double>(), 0.2, 1e-12);
  EXPECT_TRUE(s["rows"][0]["cells"]["c"]["mean"].is_null());
  EXPECT_EQ(s["rows"][0]["cells"]["c"]["failed"][0]["reason"], "no metrics.json");
  EXPECT_EQ(s["runs"].size(), runs_.size());
}

}  // namespace
}  // namespace dsgx::app
