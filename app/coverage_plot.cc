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

struct Series {
  const std::vector<double>* t;
  const std::vector<double>* y;
  cv::Scalar color;
};

// One panel: every curve y(t) from 0 to the largest maximum, axes labelled with their extremes.
void drawPanel(cv::Mat& img, int top, const std::string& label, const std::vector<Series>& series) {
  const int x0 = kMarginLeft, x1 = kWidth - kMarginRight;
  const int y0 = top + kPanelHeight - kMarginY, y1 = top + kMarginY;
  const cv::Scalar axis(90, 90, 90);
  cv::line(img, {x0, y0}, {x1, y0}, axis, 1, cv::LINE_AA);
  cv::line(img, {x0, y0}, {x0, y1}, axis, 1, cv::LINE_AA);
  double t_max = 1e-9, y_max = 1e-9;
  bool any = false;
  for (const auto& s : series) {
    if (s.t->empty()) continue;
    any = true;
    t_max = std::max(t_max, s.t->back());
    y_max = std::max(y_max, *std::max_element(s.y->begin(), s.y->end()));
  }
  if (!any) t_max = y_max = 1.0;
  auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(img, label, {x0 + 8, y1 + 4}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, fmt::format("{:.4g}", y_max), {4, y1 + 5}, font, 0.4, axis, 1, cv::LINE_AA);
  cv::putText(img, "0", {x0 - 14, y0 + 4}, font, 0.4, axis, 1, cv::LINE_AA);
  cv::putText(img, fmt::format("{:.0f} s", t_max), {x1 - 50, y0 + 18}, font, 0.4, axis, 1,
              cv::LINE_AA);
  for (const auto& s : series) {
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < s.t->size(); ++i)
      pts.emplace_back(x0 + static_cast<int>((x1 - x0) * (*s.t)[i] / t_max),
                       y0 - static_cast<int>((y0 - y1) * (*s.y)[i] / y_max));
    if (pts.size() >= 2) cv::polylines(img, pts, false, s.color, 2, cv::LINE_AA);
  }
}

void writePng(const cv::Mat& img, const std::filesystem::path& png) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error("PNG encoding failed");
  core::writeFileAtomic(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// Distinct colours (BGR) for the curves of a comparison, in order.
cv::Scalar curveColor(std::size_t i) {
  static const std::vector<cv::Scalar> kColors = {
      {40, 40, 40},   {200, 90, 20},  {30, 140, 30}, {30, 30, 200},
      {140, 40, 140}, {20, 160, 200}, {120, 120, 0}, {80, 80, 160}};
  return kColors[i % kColors.size()];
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
    drawPanel(img, top, label, {{&t, &y, color}});
    top += kPanelHeight;
  }
  writePng(img, png);
}

void writeCoverageComparison(const std::vector<CoverageCurve>& curves, const std::string& title,
                             const std::filesystem::path& png) {
  using Get = std::function<const std::vector<double>&(const CoverageCurve&)>;
  const std::vector<std::pair<std::string, Get>> panels = {
      {"objects found", [](const CoverageCurve& c) -> const std::vector<double>& { return c.objects; }},
      {"rooms found", [](const CoverageCurve& c) -> const std::vector<double>& { return c.rooms; }},
      {"observed volume [m^3]",
       [](const CoverageCurve& c) -> const std::vector<double>& { return c.observed_volume_m3; }}};
  constexpr int kLegendRow = 18;
  const int legend_height = kLegendRow * static_cast<int>(curves.size()) + 8;
  cv::Mat img(kTitleHeight + legend_height + kPanelHeight * static_cast<int>(panels.size()), kWidth,
              CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title + " (against simulated time)", {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const int y = kTitleHeight + kLegendRow * static_cast<int>(i) + 12;
    cv::line(img, {kMarginLeft, y - 4}, {kMarginLeft + 30, y - 4}, curveColor(i), 2, cv::LINE_AA);
    cv::putText(img, curves[i].name, {kMarginLeft + 40, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  int top = kTitleHeight + legend_height;
  for (const auto& [label, get] : panels) {
    std::vector<Series> series;
    for (std::size_t i = 0; i < curves.size(); ++i)
      series.push_back({&curves[i].t_s, &get(curves[i]), curveColor(i)});
    drawPanel(img, top, label, series);
    top += kPanelHeight;
  }
  writePng(img, png);
}

}  // namespace dsgx::app
