#include "coverage_plot.h"

#include <algorithm>
#include <functional>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dsgx/core/io.h"

namespace dsgx::app {
namespace {

constexpr int kWidth = 900;
constexpr int kPanelHeight = 200;
constexpr int kTitleHeight = 30;
constexpr int kMarginLeft = 70;
constexpr int kMarginRight = 20;
constexpr int kMarginY = 25;

// One panel: the curve y(t) from 0 to its maximum, axes labelled with their extremes.
void drawPanel(cv::Mat& img, int top, const std::string& label, const std::vector<double>& t,
               const std::vector<double>& y, const cv::Scalar& color) {
  const int x0 = kMarginLeft, x1 = kWidth - kMarginRight;
  const int y0 = top + kPanelHeight - kMarginY, y1 = top + kMarginY;
  const cv::Scalar axis(90, 90, 90);
  cv::line(img, {x0, y0}, {x1, y0}, axis, 1, cv::LINE_AA);
  cv::line(img, {x0, y0}, {x0, y1}, axis, 1, cv::LINE_AA);
  const double t_max = t.empty() ? 1.0 : std::max(1e-9, t.back());
  const double y_max = y.empty() ? 1.0 : std::max(1e-9, *std::max_element(y.begin(), y.end()));
  auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(img, label, {x0 + 8, y1 + 4}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, fmt::format("{:.4g}", y_max), {4, y1 + 5}, font, 0.4, axis, 1, cv::LINE_AA);
  cv::putText(img, "0", {x0 - 14, y0 + 4}, font, 0.4, axis, 1, cv::LINE_AA);
  cv::putText(img, fmt::format("{:.0f} s", t_max), {x1 - 50, y0 + 18}, font, 0.4, axis, 1,
              cv::LINE_AA);
  std::vector<cv::Point> pts;
  for (std::size_t i = 0; i < t.size(); ++i)
    pts.emplace_back(x0 + static_cast<int>((x1 - x0) * t[i] / t_max),
                     y0 - static_cast<int>((y0 - y1) * y[i] / y_max));
  if (pts.size() >= 2) cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
}

}  // namespace

void writeCoveragePlot(const std::vector<builder::CoverageSample>& samples, const std::string& title,
                       const std::filesystem::path& png) {
  using Get = std::function<double(const builder::CoverageSample&)>;
  const std::vector<std::tuple<std::string, Get, cv::Scalar>> panels = {
      {"observed volume [m^3]", [](const auto& s) { return s.observed_volume_m3; },
       cv::Scalar(180, 90, 20)},
      {"objects", [](const auto& s) { return static_cast<double>(s.objects); }, cv::Scalar(30, 140, 30)},
      {"rooms", [](const auto& s) { return static_cast<double>(s.rooms); }, cv::Scalar(30, 30, 200)},
      {"places", [](const auto& s) { return static_cast<double>(s.places); }, cv::Scalar(140, 40, 140)}};
  cv::Mat img(kTitleHeight + kPanelHeight * static_cast<int>(panels.size()), kWidth, CV_8UC3,
              cv::Scalar(255, 255, 255));
  cv::putText(img, title + " (against simulated time)", {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<double> t;
  for (const auto& s : samples) t.push_back(s.t_s);
  int top = kTitleHeight;
  for (const auto& [label, get, color] : panels) {
    std::vector<double> y;
    for (const auto& s : samples) y.push_back(get(s));
    drawPanel(img, top, label, t, y, color);
    top += kPanelHeight;
  }
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error("PNG encoding failed");
  core::writeFileAtomic(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace dsgx::app
