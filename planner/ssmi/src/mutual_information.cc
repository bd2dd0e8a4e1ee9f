#include "dsgx/ssmi/mutual_information.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace dsgx::ssmi {
namespace {

// A belief as groups of classes sharing one log-odds: the top-k entries (multiplicity 1) and the
// rest (multiplicity K - count). Free is implicit (log-odds 0).
struct Groups {
  std::array<double, kMaxTopK + 2> h{};
  std::array<double, kMaxTopK + 2> m{};
  int n = 0;
};

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

// log(1 + sum_g m_g e^{h_g}).
double logPartition(const Groups& g) {
  double hi = 0.0;
  for (int i = 0; i < g.n; ++i)
    if (g.m[i] > 0) hi = std::max(hi, g.h[i]);
  double s = std::exp(-hi);
  for (int i = 0; i < g.n; ++i)
    if (g.m[i] > 0) s += g.m[i] * std::exp(g.h[i] - hi);
  return hi + std::log(s);
}

// KL(post || prior) for two beliefs over the same groups.
double groupKl(const Groups& post, const Groups& prior, double log_z_prior) {
  const double log_z_post = logPartition(post);
  double kl = log_z_prior - log_z_post;
  for (int i = 0; i < post.n; ++i)
    if (post.m[i] > 0)
      kl += post.m[i] * std::exp(post.h[i] - log_z_post) * (post.h[i] - prior.h[i]);
  return std::max(0.0, kl);
}

float clampH(const SemanticModel& model, double h) {
  return std::clamp(static_cast<float>(h), model.clamp_min, model.clamp_max);
}

// sum_{i<w} q^i and sum_{i<w} i q^i.
void geometricSums(double q, int w, double& s0, double& s1) {
  if (1.0 - q < 1e-3 || w <= 4) {  // the closed forms cancel badly near q = 1
    s0 = s1 = 0.0;
    double qi = 1.0;
    for (int i = 0; i < w; ++i) {
      s0 += qi;
      s1 += i * qi;
      qi *= q;
    }
    return;
  }
  const double qw = std::pow(q, w);
  const double one_minus = 1.0 - q;
  s0 = (1.0 - qw) / one_minus;
  // sum_{i<w} i q^i = q (1 - w q^{w-1} + (w - 1) q^w) / (1 - q)^2 = (q - w q^w + (w - 1) q^{w+1}) / (1 - q)^2.
  s1 = (q - w * qw + (w - 1.0) * qw * q) / (one_minus * one_minus);
}

}  // namespace

double klDivergence(const SemanticModel& model, const CellBelief& post, const CellBelief& prior) {
  // Over the union of both top-k sets; the classes in neither share both rests.
  std::array<std::uint16_t, 2 * kMaxTopK> seen{};
  int n_seen = 0;
  auto once = [&](std::uint16_t id) {
    for (int i = 0; i < n_seen; ++i)
      if (seen[i] == id) return;
    seen[n_seen++] = id;
  };
  for (int i = 0; i < post.count; ++i) once(post.class_id[i]);
  for (int i = 0; i < prior.count; ++i) once(prior.class_id[i]);
  const double log_z_prior = softplus(prior.occupancy_log_odds);
  const double log_z_post = softplus(post.occupancy_log_odds);
  double kl = log_z_prior - log_z_post;
  for (int i = 0; i < n_seen; ++i) {
    const double hq = post.logOdds(seen[i]);
    const double hp = prior.logOdds(seen[i]);
    kl += std::exp(hq - log_z_post) * (hq - hp);
  }
  const double rest_n = model.num_classes - n_seen;
  if (rest_n > 0)
    kl += rest_n * std::exp(post.rest_log_odds - log_z_post) * (post.rest_log_odds - prior.rest_log_odds);
  return std::max(0.0, kl);
}

CellInformation cellInformation(const SemanticModel& model, const CellBelief& b) {
  CellInformation out;
  const double log_z = softplus(b.occupancy_log_odds);
  out.free_probability = std::exp(-log_z);
  const int n_rest = model.num_classes - b.count;
  Groups prior;
  for (int i = 0; i < b.count; ++i) {
    prior.h[i] = b.log_odds[i];
    prior.m[i] = 1.0;
  }
  prior.n = b.count;
  // Pass-through: every group moves by `miss`.
  if (n_rest > 0) {
    prior.h[prior.n] = b.rest_log_odds;
    prior.m[prior.n] = n_rest;
    ++prior.n;
  }
  Groups post = prior;
  for (int i = 0; i < post.n; ++i) post.h[i] = clampH(model, prior.h[i] + model.miss);
  out.miss_information = groupKl(post, prior, log_z);
  // Hits on each top-k class.
  double hit = 0.0;
  for (int k = 0; k < b.count; ++k) {
    for (int i = 0; i < prior.n; ++i)
      post.h[i] = clampH(model, prior.h[i] + (i == k ? model.hit : model.hit_other));
    hit += std::exp(prior.h[k] - log_z) * groupKl(post, prior, log_z);
  }
  // A hit on one rest class: that class splits off the rest.
  if (n_rest > 0) {
    Groups pr = prior;
    pr.m[b.count] = n_rest - 1.0;
    pr.h[pr.n] = b.rest_log_odds;
    pr.m[pr.n] = 1.0;
    ++pr.n;
    Groups po = pr;
    for (int i = 0; i + 1 < pr.n; ++i) po.h[i] = clampH(model, pr.h[i] + model.hit_other);
    po.h[pr.n - 1] = clampH(model, pr.h[pr.n - 1] + model.hit);
    hit += n_rest * std::exp(b.rest_log_odds - log_z) * groupKl(po, pr, log_z);
  }
  out.hit_information = hit;
  return out;
}

double rayInformation(const SemanticModel& model, const std::vector<CellBelief>& cells,
                      double min_reach_probability) {
  double info = 0.0, reach = 1.0, miss_sum = 0.0;
  for (const CellBelief& c : cells) {
    if (reach < min_reach_probability) break;
    const CellInformation ci = cellInformation(model, c);
    info += reach * (ci.hit_information + (1.0 - ci.free_probability) * miss_sum);
    reach *= ci.free_probability;
    miss_sum += ci.miss_information;
  }
  return info;
}

double rayInformation(const SemanticModel& model, const std::vector<RaySegment>& segments,
                      double min_reach_probability) {
  double info = 0.0, reach = 1.0, miss_sum = 0.0;
  for (const RaySegment& s : segments) {
    if (reach < min_reach_probability) break;
    const CellInformation ci = cellInformation(model, s.belief);
    const double q = ci.free_probability;
    const double o = 1.0 - q;
    double s0 = 0.0, s1 = 0.0;
    geometricSums(q, s.cells, s0, s1);
    info += reach * ((ci.hit_information + o * miss_sum) * s0 + o * ci.miss_information * s1);
    reach *= std::pow(q, s.cells);
    miss_sum += s.cells * ci.miss_information;
  }
  return info;
}

}  // namespace dsgx::ssmi
