// The plan picture's scale: the configured pixels per metre, kept so that the longer side stays
// between kPlanMinSidePx and kPlanMaxSidePx; and a written plan of the bundled studio has the
// size that scale gives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "dsgx/mesh/scene_io.h"
#include "plan_image.h"

namespace dsgx::app {
namespace {

TEST(PlanImage, ScaleKeepsTheLongerSideWithinBounds) {
  EXPECT_DOUBLE_EQ(planScale(40.0, 50.0, 20.0), 40.0);                 // 2000 px: as set
  EXPECT_DOUBLE_EQ(planScale(40.0, 8.0, 6.0), kPlanMinSidePx / 8.0);    // 320 px -> 1200
  EXPECT_DOUBLE_EQ(planScale(40.0, 6.0, 8.0), kPlanMinSidePx / 8.0);    // either side
  EXPECT_DOUBLE_EQ(planScale(40.0, 200.0, 30.0), kPlanMaxSidePx / 200.0);  // 8000 px -> 4000
  EXPECT_DOUBLE_EQ(planScale(400.0, 30.0, 1.0), kPlanMaxSidePx / 30.0);
  EXPECT_GT(planScale(40.0, 0.0, 0.0), 0.0);  // a degenerate plan still has a finite scale
  EXPECT_TRUE(std::isfinite(planScale(40.0, 0.0, 0.0)));
}

TEST(PlanImage, StudioPlanHasTheBoundedSize) {
  const mesh::Scene scene = mesh::loadScene("studio", mesh::ImportConfig{});
  const auto dir = std::filesystem::temp_directory_path() / "dsgx_test_plan_image";
  std::filesystem::create_directories(dir);
  const auto png = dir / "plan.png";
  writePlanImage(scene, png, 40.0);
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  const auto b = scene.bounds();  // plus 0.5 m of margin on every side, as the plan is cropped
  const Eigen::Vector2d lo = b.min().head<2>().cast<double>() - Eigen::Vector2d::Constant(0.5);
  const Eigen::Vector2d hi = b.max().head<2>().cast<double>() + Eigen::Vector2d::Constant(0.5);
  const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
  const double scale = planScale(40.0, w, h);
  EXPECT_EQ(img.cols, static_cast<int>(std::ceil(w * scale)));
  EXPECT_EQ(img.rows, static_cast<int>(std::ceil(h * scale)));
  EXPECT_GE(std::max(img.cols, img.rows), static_cast<int>(kPlanMinSidePx));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::app
