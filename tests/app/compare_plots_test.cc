// Coverage curves of the comparison: coverage.csv parsing, the mean over seeds on the union of
// sample times (each curve holding its last value), and the per-scene plot.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "compare_plots.h"
#include "compare_test_util.h"

namespace dsgx::app {
namespace {

CoverageCurve curve(std::vector<double> t, std::vector<double> objects) {
  CoverageCurve c;
  c.t_s = t;
  c.objects = objects;
  c.rooms = objects;
  for (const double o : objects) c.observed_volume_m3.push_back(10 * o);
  return c;
}

TEST(ComparePlots, MeanHoldsLastValues) {
  const CoverageCurve a = curve({0, 5, 10}, {0, 2, 4});
  const CoverageCurve b = curve({0, 5}, {0, 6});
  const CoverageCurve c = curve({2.5}, {3});
  const CoverageCurve m = meanCoverage({a, b, c});
  EXPECT_EQ(m.t_s, (std::vector<double>{0, 2.5, 5, 10}));
  // t=0: a 0, b 0, c (before its start) 3; t=2.5: 0, 0, 3; t=5: 2, 6, 3; t=10: 4, 6, 3.
  EXPECT_EQ(m.objects, (std::vector<double>{1, 1, 11.0 / 3, 13.0 / 3}));
  EXPECT_DOUBLE_EQ(m.observed_volume_m3[3], 130.0 / 3);
  EXPECT_TRUE(meanCoverage({}).t_s.empty());
}

TEST(ComparePlots, ReadsCoverageCsv) {
  const auto dir = test::freshDir("compare_plots_csv");
  core::writeFileAtomic(dir / "ok.csv", "t_s,observed_volume_m3,objects,rooms,places\n"
                                        "0.000,3.2040,0,1,12\n5.000,29.9660,17,2,101\n");
  const auto c = readCoverageCsv(dir / "ok.csv");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->t_s, (std::vector<double>{0, 5}));
  EXPECT_EQ(c->objects, (std::vector<double>{0, 17}));
  EXPECT_EQ(c->rooms, (std::vector<double>{1, 2}));
  EXPECT_DOUBLE_EQ(c->observed_volume_m3[1], 29.966);
  core::writeFileAtomic(dir / "bad.csv", "t_s,observed_volume_m3,objects,rooms,places\n0,x\n");
  EXPECT_FALSE(readCoverageCsv(dir / "bad.csv"));
  EXPECT_FALSE(readCoverageCsv(dir / "none.csv"));
  std::filesystem::remove_all(dir);
}

TEST(ComparePlots, OnePlotPerScene) {
  const auto dir = test::freshDir("compare_plots_png");
  std::vector<RunResult> results;
  for (const auto& [scene, planner] :
       std::vector<std::pair<std::string, std::string>>{{"s1", "a"}, {"s1", "b"}, {"s2", "a"}}) {
    const CompareRun run = test::fixtureRun(scene, planner, 0);
    const auto m = test::fixtureMetrics(1, 0.1);
    const auto s = test::fixtureSummary(1);
    test::writeRunFolder(dir, run, &m, &s);
    core::writeFileAtomic(dir / run.out / "coverage.csv",
                          "t_s,observed_volume_m3,objects,rooms,places\n0,1,0,0,1\n5,9,4,1,9\n");
    results.push_back(readRunResult(dir, run));
  }
  const auto written = writeComparisonPlots(dir, buildComparisonTable(results));
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[0], dir / "s1" / "coverage.png");
  const cv::Mat img = cv::imread((dir / "s1" / "coverage.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 30 + (18 * 2 + 8) + 3 * 200);  // title, legend of 2, three panels
  // The panels are not blank: some pixels are neither white nor the grey axes.
  int coloured = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto p = img.at<cv::Vec3b>(y, x);
      if (p[0] != p[1] || p[1] != p[2]) ++coloured;
    }
  EXPECT_GT(coloured, 1000);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::app
