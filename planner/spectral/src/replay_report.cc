#include "dsgx/spectral/replay_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dsgx/core/io.h"

namespace dsgx::spectral {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void csvValue(std::ostream& out, double v) {
  if (std::isfinite(v)) out << v;  // empty field when not computed
}

struct Series {
  std::vector<double> x, y;
};

// Draws a panel with up to three series (log10 of positive values).
void drawPanel(cv::Mat& img, const cv::Rect& area, const std::string& label,
               const std::vector<Series>& series, const std::vector<cv::Scalar>& colors) {
  cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
  double xMin = std::numeric_limits<double>::max(), xMax = -xMin, yMin = xMin, yMax = -xMin;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.y[i] > 0)) continue;
      const double ly = std::log10(s.y[i]);
      xMin = std::min(xMin, s.x[i]);
      xMax = std::max(xMax, s.x[i]);
      yMin = std::min(yMin, ly);
      yMax = std::max(yMax, ly);
    }
  cv::putText(img, label, cv::Point(area.x + 8, area.y + 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (xMin > xMax) return;
  if (yMax - yMin < 1e-12) {
    yMin -= 0.5;
    yMax += 0.5;
  }
  if (xMax - xMin < 1e-12) xMax = xMin + 1;
  std::ostringstream range;
  range << std::setprecision(3) << "log10: " << yMin << " .. " << yMax;
  cv::putText(img, range.str(), cv::Point(area.x + area.width - 190, area.y + 18),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  const int pad = 26;
  auto map = [&](double x, double y) {
    const double u = (x - xMin) / (xMax - xMin), v = (std::log10(y) - yMin) / (yMax - yMin);
    return cv::Point(area.x + pad + static_cast<int>(u * (area.width - 2 * pad)),
                     area.y + area.height - pad / 2 - static_cast<int>(v * (area.height - 2 * pad)));
  };
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    bool havePrev = false;
    cv::Point prev;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.y[i] > 0)) {
        havePrev = false;
        continue;
      }
      const cv::Point p = map(s.x[i], s.y[i]);
      if (havePrev) cv::line(img, prev, p, colors[k], 1, cv::LINE_AA);
      else cv::circle(img, p, 1, colors[k], -1);
      prev = p;
      havePrev = true;
    }
  }
}

}  // namespace

std::string stepsCsv(const std::vector<ReplayStep>& steps) {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "step,nodes,edges";
  for (const char* path : {"laplacian", "fim_sparse", "fim_dense"})
    for (const char* c : {"T", "D", "E", "Etilde", "A"}) out << ',' << c << '_' << path;
  out << ",time_laplacian_s,time_fim_sparse_s,time_fim_dense_s,cpu_laplacian_s,cpu_fim_sparse_s"
      << ",factor_nnz_laplacian,factor_nnz_fim\n";
  for (const ReplayStep& s : steps) {
    out << s.step << ',' << s.nodes << ',' << s.edges;
    for (const Criteria* c : {&s.laplacian, &s.fim_sparse, &s.fim_dense})
      for (double v : {c->t, c->d, c->e, c->e_tilde, c->a}) {
        out << ',';
        csvValue(out, v);
      }
    out << ',' << s.time_laplacian_s << ',' << s.time_fim_sparse_s << ',';
    csvValue(out, s.time_fim_dense_s);
    out << ',' << s.cpu_laplacian_s << ',' << s.cpu_fim_sparse_s << ',' << s.factor_nnz_laplacian
        << ',' << s.factor_nnz_fim << '\n';
  }
  return out.str();
}

nlohmann::json summaryJson(const ReplaySummary& s) {
  nlohmann::json j;
  j["nodes"] = s.nodes;
  j["edges"] = s.edges;
  auto crit = [](const CriterionSummary& c) {
    return nlohmann::json{{"median_error_pct", number(c.median_error_pct)},
                          {"max_error_pct", number(c.max_error_pct)}};
  };
  j["criteria"] = {{"T", crit(s.t)}, {"D", crit(s.d)}, {"E", crit(s.e)}, {"Etilde", crit(s.e_tilde)}};
  j["time_fim_dense_s"] = s.time_fim_dense_s;
  j["time_fim_sparse_s"] = s.time_fim_sparse_s;
  j["time_laplacian_s"] = s.time_laplacian_s;
  j["dense_steps"] = s.dense_steps;
  j["time_reduction"] = s.time_reduction ? nlohmann::json(*s.time_reduction) : nlohmann::json();
  j["sparse_over_laplacian_time"] = number(s.sparse_speedup);
  j["cpu_laplacian_s"] = s.cpu_laplacian_s;
  j["cpu_fim_sparse_s"] = s.cpu_fim_sparse_s;
  j["sparse_over_laplacian_cpu"] = number(s.sparse_speedup_cpu);
  j["max_sparse_dense_rel_diff"] = number(s.max_sparse_dense_rel_diff);
  j["warm_start"] = s.warm_start;
  j["reuse_ordering"] = s.reuse_ordering;
  j["fresh_orderings"] = {{"laplacian", s.fresh_orderings_laplacian},
                          {"fim_sparse", s.fresh_orderings_fim}};
  j["factor_nnz_sum"] = {{"laplacian", s.factor_nnz_laplacian}, {"fim_sparse", s.factor_nnz_fim}};
  j["optimizer"] = {{"initial_cost", s.optimizer.initial_cost},
                    {"final_cost", s.optimizer.final_cost},
                    {"iterations", s.optimizer.iterations},
                    {"converged", s.optimizer.converged},
                    {"time_s", s.optimizer.time_s}};
  return j;
}

std::vector<std::uint8_t> criteriaPng(const std::vector<ReplayStep>& steps,
                                      const std::string& title) {
  const int width = 1000, panelH = 180, top = 30;
  cv::Mat img(top + 5 * panelH, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title + "  (blue: FIM sparse, red: Laplacian, green: FIM dense)",
              cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  const std::vector<cv::Scalar> colors = {cv::Scalar(200, 60, 0), cv::Scalar(0, 0, 220),
                                          cv::Scalar(0, 160, 0)};
  using Getter = double (*)(const Criteria&);
  const std::pair<const char*, Getter> panels[] = {
      {"T-opt", [](const Criteria& c) { return c.t; }},
      {"D-opt", [](const Criteria& c) { return c.d; }},
      {"E-opt", [](const Criteria& c) { return c.e; }},
      {"Etilde-opt", [](const Criteria& c) { return c.e_tilde; }}};
  int row = 0;
  for (const auto& [label, get] : panels) {
    std::vector<Series> series(3);
    for (const ReplayStep& s : steps) {
      const double x = static_cast<double>(s.step);
      series[0].x.push_back(x);
      series[0].y.push_back(get(s.fim_sparse));
      series[1].x.push_back(x);
      series[1].y.push_back(get(s.laplacian));
      if (std::isfinite(get(s.fim_dense))) {
        series[2].x.push_back(x);
        series[2].y.push_back(get(s.fim_dense));
      }
    }
    drawPanel(img, cv::Rect(5, top + row * panelH, width - 10, panelH - 5), label, series, colors);
    ++row;
  }
  std::vector<Series> times(3);
  for (const ReplayStep& s : steps) {
    const double x = static_cast<double>(s.step);
    times[0].x.push_back(x);
    times[0].y.push_back(s.time_fim_sparse_s);
    times[1].x.push_back(x);
    times[1].y.push_back(s.time_laplacian_s);
    if (std::isfinite(s.time_fim_dense_s)) {
      times[2].x.push_back(x);
      times[2].y.push_back(s.time_fim_dense_s);
    }
  }
  drawPanel(img, cv::Rect(5, top + row * panelH, width - 10, panelH - 5), "time per step (s)",
            times, colors);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("PNG encoding failed");
  return png;
}

void writeReplayOutputs(const ReplayResult& result, const std::filesystem::path& dir,
                        const std::string& title) {
  core::writeFileAtomic(dir / "steps.csv", stepsCsv(result.steps));
  core::writeFileAtomic(dir / "summary.json", summaryJson(result.summary).dump(2) + "\n");
  const std::vector<std::uint8_t> png = criteriaPng(result.steps, title);
  // imencode picks the encoder from ".png" explicitly, so the temp name needs no extension.
  core::writeFileAtomic(dir / "criteria.png",
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

nlohmann::json criteriaJson(const Criteria& c) {
  return {{"T", number(c.t)}, {"D", number(c.d)}, {"A", number(c.a)}, {"E", number(c.e)},
          {"Etilde", number(c.e_tilde)}};
}

}  // namespace dsgx::spectral
