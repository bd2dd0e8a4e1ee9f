#include "dsgx/ssmi/semantic_octree.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include <fmt/format.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTreeBaseImpl.h>
#include <octomap/OcTreeDataNode.h>

#include "dsgx/core/error.h"

namespace dsgx::ssmi {
namespace {

// log(sum_i m_i e^{v_i}) over (value, multiplicity) pairs, stably.
template <std::size_t N>
double logSumExp(const std::array<double, N>& v, const std::array<double, N>& m, std::size_t n) {
  double hi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    if (m[i] > 0) hi = std::max(hi, v[i]);
  if (!std::isfinite(hi)) return -INFINITY;
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (m[i] > 0) s += m[i] * std::exp(v[i] - hi);
  return hi + std::log(s);
}

int restCount(const SemanticModel& model, const CellBelief& c) { return model.num_classes - c.count; }

// Rest mass after one more class of log-odds h joins the n classes at `rest`.
float mergeIntoRest(float rest, int n, float h) {
  if (n <= 0) return h;
  const double hi = std::max(rest, h);
  return static_cast<float>(hi + std::log((n * std::exp(rest - hi) + std::exp(h - hi)) / (n + 1)));
}

// Sorts the entries (decreasing h, then class id), moves the surplus and the entries not above
// the rest into the rest, clamps and refreshes the occupancy.
void normalise(const SemanticModel& model, std::array<std::uint16_t, kMaxTopK + 1>& ids,
               std::array<float, kMaxTopK + 1>& h, int count, float rest, CellBelief& out) {
  for (int i = 0; i < count; ++i) h[i] = std::clamp(h[i], model.clamp_min, model.clamp_max);
  rest = std::clamp(rest, model.clamp_min, model.clamp_max);
  std::array<int, kMaxTopK + 1> order{};
  for (int i = 0; i < count; ++i) order[i] = i;
  // Insertion sort of at most kMaxTopK + 1 entries (std::sort's unrolled insertion step
  // trips GCC 12's -Warray-bounds on so short a range under the sanitizers).
  const auto before = [&](int a, int b) { return h[a] != h[b] ? h[a] > h[b] : ids[a] < ids[b]; };
  for (int i = 1; i < count; ++i)
    for (int j = i; j > 0 && before(order[j], order[j - 1]); --j) std::swap(order[j], order[j - 1]);
  int n_rest = model.num_classes - count;
  while (count > model.top_k || (count > 0 && n_rest > 0 && h[order[count - 1]] <= rest)) {
    const float last = h[order[count - 1]];
    if (!(n_rest > 0 && last == rest)) rest = mergeIntoRest(rest, n_rest, last);
    --count;
    ++n_rest;
  }
  if (n_rest == 0) rest = model.clamp_min;  // canonical: no class is in the rest
  out.count = static_cast<std::uint8_t>(count);
  for (int i = 0; i < kMaxTopK; ++i) {
    out.class_id[i] = i < count ? ids[order[i]] : 0;
    out.log_odds[i] = i < count ? h[order[i]] : 0.0f;
  }
  out.rest_log_odds = std::clamp(rest, model.clamp_min, model.clamp_max);
  refreshOccupancy(model, out);
}

void unpack(const CellBelief& c, std::array<std::uint16_t, kMaxTopK + 1>& ids,
            std::array<float, kMaxTopK + 1>& h) {
  for (int i = 0; i < c.count; ++i) {
    ids[i] = c.class_id[i];
    h[i] = c.log_odds[i];
  }
}

// ---- the OctoMap tree -------------------------------------------------------------------------

class SemanticNode : public octomap::OcTreeDataNode<CellBelief> {
 public:
  SemanticNode() = default;
};

struct Located {
  const SemanticNode* node = nullptr;  // the leaf, or null when the region is unobserved
  unsigned depth = 0;                  // depth of the leaf, or of the missing child
};

class SemanticTree : public octomap::OcTreeBaseImpl<SemanticNode, octomap::AbstractOcTree> {
  using Base = octomap::OcTreeBaseImpl<SemanticNode, octomap::AbstractOcTree>;

 public:
  explicit SemanticTree(double resolution) : Base(resolution) {}
  SemanticTree* create() const override { return new SemanticTree(resolution); }
  std::string getTreeType() const override { return "DsgxSemanticOcTree"; }

  // Applies fn to the leaf of `key` (created from `prior` when unobserved; pruned leaves are
  // expanded first), then prunes and refreshes inner nodes on the way up (OctoMap's
  // updateNodeRecurs).
  template <class F>
  void update(const octomap::OcTreeKey& key, const CellBelief& prior, F&& fn) {
    if (root == nullptr) {
      root = new SemanticNode();
      root->setValue(prior);
      ++tree_size;
      updateRecurs(root, true, key, 0, prior, fn);
    } else {
      updateRecurs(root, false, key, 0, prior, fn);
    }
  }

  Located locate(const octomap::OcTreeKey& key) const {
    const SemanticNode* n = root;
    if (n == nullptr) return {nullptr, 0};
    for (unsigned d = 0; d < tree_depth; ++d) {
      if (!nodeHasChildren(n)) return {n, d};
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - d));
      if (!nodeChildExists(n, pos)) return {nullptr, d + 1};
      n = getNodeChild(n, pos);
    }
    return {n, tree_depth};
  }

  unsigned depth() const { return tree_depth; }
  const SemanticNode* rootNode() const { return root; }

 private:
  template <class F>
  void updateRecurs(SemanticNode* node, bool just_created, const octomap::OcTreeKey& key,
                    unsigned depth, const CellBelief& prior, F& fn) {
    if (depth == tree_depth) {
      CellBelief v = node->getValue();
      fn(v);
      node->setValue(v);
      return;
    }
    const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - depth));
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);  // a pruned leaf: its children inherit its belief
      } else {
        createNodeChild(node, pos)->setValue(prior);
        created = true;
      }
    }
    updateRecurs(getNodeChild(node, pos), created, key, depth + 1, prior, fn);
    if (!pruneNode(node)) {
      // Inner node: the most occupied child's belief (OctoMap's max rule).
      const SemanticNode* best = nullptr;
      for (unsigned i = 0; i < 8; ++i)
        if (nodeChildExists(node, i)) {
          const SemanticNode* c = getNodeChild(node, i);
          if (best == nullptr ||
              c->getValue().occupancy_log_odds > best->getValue().occupancy_log_odds)
            best = c;
        }
      if (best != nullptr) node->setValue(best->getValue());
    }
  }
};

bool sameRegion(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b, unsigned depth,
                unsigned tree_depth) {
  if (depth == 0) return true;
  const unsigned shift = tree_depth - depth;
  for (int i = 0; i < 3; ++i)
    if ((a[i] >> shift) != (b[i] >> shift)) return false;
  return true;
}

octomap::point3d toPoint(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

}  // namespace

// ---- model and beliefs ------------------------------------------------------------------------

SemanticModel SemanticModel::fromConfig(const SemanticOctreeConfig& c, const std::string& prefix) {
  config::validateConfig(c, prefix);
  const double k = c.num_classes;
  if (c.num_classes > 1 && c.label_accuracy < 1.0 / k)
    throw InputError(fmt::format("config key '{}.label_accuracy': value {} is below 1 / "
                                 "num_classes = {}: a hit must favour the observed class",
                                 prefix, c.label_accuracy, 1.0 / k));
  SemanticModel m;
  m.num_classes = c.num_classes;
  m.top_k = std::min(c.top_k, c.num_classes);
  const double p0 = c.prior_occupancy_probability;
  const double h0 = std::log(p0 / (k * (1.0 - p0)));
  m.prior = static_cast<float>(h0);
  m.miss = static_cast<float>(std::log(c.miss_probability / (1.0 - c.miss_probability)));
  const double free_hit = 1.0 - c.hit_probability;
  const double p_y = c.hit_probability * (c.num_classes > 1 ? c.label_accuracy : 1.0);
  m.hit = static_cast<float>(std::log(p_y / free_hit) - h0);
  if (c.num_classes > 1) {
    const double p_other = std::max(1e-12, c.hit_probability * (1.0 - c.label_accuracy) / (k - 1.0));
    m.hit_other = static_cast<float>(std::log(p_other / free_hit) - h0);
  }
  const double pmin = c.clamp_min_occupancy;
  m.clamp_min = static_cast<float>(std::log(pmin / (k * (1.0 - pmin))));
  m.clamp_max = static_cast<float>(
      std::log(c.clamp_max_class_probability / (1.0 - c.clamp_max_class_probability)));
  if (!(m.clamp_min < m.prior && m.prior < m.clamp_max))
    throw InputError(fmt::format("config key '{}.clamp_min_occupancy': the clamps [{:.3f}, {:.3f}] "
                                 "must enclose the prior log-odds {:.3f}",
                                 prefix, m.clamp_min, m.clamp_max, m.prior));
  m.occupied_threshold_log_odds =
      static_cast<float>(std::log(c.occupied_threshold / (1.0 - c.occupied_threshold)));
  return m;
}

CellBelief CellBelief::prior(const SemanticModel& model) {
  CellBelief c;
  c.rest_log_odds = model.prior;
  refreshOccupancy(model, c);
  return c;
}

double CellBelief::occupancyProbability() const {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(occupancy_log_odds)));
}

float CellBelief::logOdds(std::uint16_t id) const {
  for (int i = 0; i < count; ++i)
    if (class_id[i] == id) return log_odds[i];
  return rest_log_odds;
}

double CellBelief::classProbability(const SemanticModel& model, std::uint16_t id) const {
  (void)model;
  // p(c) = e^{h_c} p(free), p(free) = 1 / (1 + e^{occupancy log-odds}).
  return std::exp(static_cast<double>(logOdds(id))) * freeProbability();
}

std::optional<std::uint16_t> CellBelief::topClass() const {
  if (count == 0) return std::nullopt;
  return class_id[0];
}

void refreshOccupancy(const SemanticModel& model, CellBelief& c) {
  std::array<double, kMaxTopK + 1> v{};
  std::array<double, kMaxTopK + 1> m{};
  for (int i = 0; i < c.count; ++i) {
    v[i] = c.log_odds[i];
    m[i] = 1.0;
  }
  v[c.count] = c.rest_log_odds;
  m[c.count] = restCount(model, c);
  c.occupancy_log_odds = static_cast<float>(logSumExp(v, m, c.count + 1u));
}

void applyMiss(const SemanticModel& model, CellBelief& c) {
  std::array<std::uint16_t, kMaxTopK + 1> ids{};
  std::array<float, kMaxTopK + 1> h{};
  unpack(c, ids, h);
  for (int i = 0; i < c.count; ++i) h[i] += model.miss;
  const float rest = restCount(model, c) > 0 ? c.rest_log_odds + model.miss : c.rest_log_odds;
  normalise(model, ids, h, c.count, rest, c);
}

void applyHit(const SemanticModel& model, std::uint16_t class_id, CellBelief& c) {
  if (class_id >= model.num_classes)
    throw std::invalid_argument(fmt::format("ssmi: class {} outside [0, {})", class_id, model.num_classes));
  std::array<std::uint16_t, kMaxTopK + 1> ids{};
  std::array<float, kMaxTopK + 1> h{};
  unpack(c, ids, h);
  int count = c.count;
  int n_rest = restCount(model, c);
  int idx = -1;
  for (int i = 0; i < count; ++i)
    if (ids[i] == class_id) idx = i;
  if (idx < 0) {  // from the rest (which then has one class fewer)
    idx = count++;
    ids[idx] = class_id;
    h[idx] = c.rest_log_odds;
    --n_rest;
  }
  for (int i = 0; i < count; ++i) h[i] += i == idx ? model.hit : model.hit_other;
  const float rest = n_rest > 0 ? c.rest_log_odds + model.hit_other : c.rest_log_odds;
  normalise(model, ids, h, count, rest, c);
}

// ---- the octree -------------------------------------------------------------------------------

struct SemanticOctree::Impl {
  explicit Impl(double resolution) : tree(resolution) {}
  SemanticTree tree;
};

SemanticOctree::SemanticOctree(const SemanticOctreeConfig& config, const std::string& prefix)
    : config_(config), model_(SemanticModel::fromConfig(config, prefix)),
      impl_(std::make_unique<Impl>(config.resolution_m)) {}
SemanticOctree::~SemanticOctree() = default;
SemanticOctree::SemanticOctree(SemanticOctree&&) noexcept = default;
SemanticOctree& SemanticOctree::operator=(SemanticOctree&&) noexcept = default;

std::size_t SemanticOctree::insertRays(const std::vector<RayObservation>& rays) {
  SemanticTree& tree = impl_->tree;
  octomap::KeySet free_cells;
  // Hits: the first ray's class per cell (pixel order), so that a batch is deterministic.
  std::unordered_map<octomap::OcTreeKey, std::uint16_t, octomap::OcTreeKey::KeyHash> hit_cells;
  std::vector<octomap::OcTreeKey> hit_order;
  octomap::KeyRay keys;
  for (const RayObservation& r : rays) {
    octomap::OcTreeKey end_key;
    if (!tree.coordToKeyChecked(toPoint(r.end), end_key)) continue;
    if (tree.computeRayKeys(toPoint(r.origin), toPoint(r.end), keys))
      free_cells.insert(keys.begin(), keys.end());
    if (r.hit) {
      if (hit_cells.emplace(end_key, r.class_id).second) hit_order.push_back(end_key);
    } else {
      free_cells.insert(end_key);
    }
  }
  const CellBelief prior = CellBelief::prior(model_);
  // Free cells in key order (the set's own order depends on its bucket count).
  std::vector<octomap::OcTreeKey> free_order;
  free_order.reserve(free_cells.size());
  for (const auto& k : free_cells)
    if (!hit_cells.count(k)) free_order.push_back(k);
  std::sort(free_order.begin(), free_order.end(), [](const auto& a, const auto& b) {
    return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
  });
  for (const auto& k : free_order) tree.update(k, prior, [&](CellBelief& c) { applyMiss(model_, c); });
  for (const auto& k : hit_order) {
    const std::uint16_t cls = hit_cells.at(k);
    tree.update(k, prior, [&](CellBelief& c) { applyHit(model_, cls, c); });
  }
  return free_order.size() + hit_order.size();
}

void SemanticOctree::updateCell(const Eigen::Vector3d& point, std::optional<std::uint16_t> hit_class) {
  SemanticTree& tree = impl_->tree;
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(toPoint(point), key))
    throw std::invalid_argument("ssmi: point outside the octree's range");
  const CellBelief prior = CellBelief::prior(model_);
  tree.update(key, prior, [&](CellBelief& c) {
    if (hit_class)
      applyHit(model_, *hit_class, c);
    else
      applyMiss(model_, c);
  });
}

std::optional<CellBelief> SemanticOctree::findCell(const Eigen::Vector3d& point) const {
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(toPoint(point), key)) return std::nullopt;
  const Located l = impl_->tree.locate(key);
  if (l.node == nullptr) return std::nullopt;
  return l.node->getValue();
}

std::optional<double> SemanticOctree::findLeafSizeM(const Eigen::Vector3d& point) const {
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(toPoint(point), key)) return std::nullopt;
  const Located l = impl_->tree.locate(key);
  if (l.node == nullptr) return std::nullopt;
  return impl_->tree.getNodeSize(l.depth);
}

std::vector<CellBelief> SemanticOctree::rayCells(const Eigen::Vector3d& origin,
                                                 const Eigen::Vector3d& end) const {
  std::vector<CellBelief> out;
  octomap::KeyRay keys;
  if (!impl_->tree.computeRayKeys(toPoint(origin), toPoint(end), keys)) return out;
  const CellBelief prior = CellBelief::prior(model_);
  out.reserve(keys.size());
  for (const auto& k : keys) {
    const SemanticNode* n = impl_->tree.search(k);
    out.push_back(n ? n->getValue() : prior);
  }
  return out;
}

std::vector<RaySegment> SemanticOctree::raySegments(const Eigen::Vector3d& origin,
                                                    const Eigen::Vector3d& end) const {
  std::vector<RaySegment> out;
  octomap::KeyRay keys;
  const SemanticTree& tree = impl_->tree;
  if (!tree.computeRayKeys(toPoint(origin), toPoint(end), keys)) return out;
  const CellBelief prior = CellBelief::prior(model_);
  const unsigned depth = tree.depth();
  auto it = keys.begin();
  while (it != keys.end()) {
    const Located l = tree.locate(*it);
    const octomap::OcTreeKey first = *it;
    int cells = 0;
    while (it != keys.end() && sameRegion(*it, first, l.depth, depth)) {
      ++cells;
      ++it;
    }
    const bool known = l.node != nullptr;
    if (!known && !out.empty() && !out.back().known) {
      out.back().cells += cells;  // adjacent unobserved regions: one prior run
      continue;
    }
    out.push_back({known ? l.node->getValue() : prior, cells, known});
  }
  return out;
}

void SemanticOctree::forEachLeaf(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                 const std::function<void(const LeafBox&)>& fn) const {
  const SemanticTree& tree = impl_->tree;
  if (tree.rootNode() == nullptr) return;
  octomap::OcTreeKey kmin, kmax;
  const Eigen::Vector3d lo = min.cwiseMax(Eigen::Vector3d::Constant(-1e4));
  const Eigen::Vector3d hi = max.cwiseMin(Eigen::Vector3d::Constant(1e4));
  if (!tree.coordToKeyChecked(toPoint(lo), kmin) || !tree.coordToKeyChecked(toPoint(hi), kmax)) return;
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), e = tree.end_leafs_bbx(); it != e; ++it) {
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    fn({c.array() - half, c.array() + half, it->getValue().occupancyProbability()});
  }
}

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> SemanticOctree::bounds() const {
  const SemanticTree& tree = impl_->tree;
  if (tree.rootNode() == nullptr) return std::nullopt;
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  return std::make_pair(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
}

OctreeStats SemanticOctree::stats() const {
  const SemanticTree& tree = impl_->tree;
  return {tree.size(), tree.getNumLeafNodes(), tree.memoryUsage()};
}

}  // namespace dsgx::ssmi
