#include "plan_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "dsgx/core/io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/render/palette.h"

namespace dsgx::app {
namespace {

cv::Scalar bgr(const std::array<std::uint8_t, 3>& rgb) { return {double(rgb[2]), double(rgb[1]), double(rgb[0])}; }

cv::Scalar classColour(const std::string& name) {
  return bgr(mesh::classColor(mesh::findClass(name).value_or(mesh::otherClass())));
}

// The colour of a room index, shared with the 3D view (render/palette.h).
cv::Scalar roomColour(int index) { return bgr(render::roomColor(index)); }

// World metres -> pixels, y up.
struct Projection {
  Eigen::Vector2d lo, hi;
  double scale = 1.0;
  cv::Point operator()(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround((p.x() - lo.x()) * scale)),
            static_cast<int>(std::lround((hi.y() - p.y()) * scale))};
  }
};

// The four floor corners of an oriented box (its two most horizontal axes).
std::vector<cv::Point> boxFootprint(const Projection& px, const Eigen::Vector3d& center,
                                    const Eigen::Vector3d& e, const Eigen::Matrix3d& rotation) {
  int zaxis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(rotation(2, k)) > std::abs(rotation(2, zaxis))) zaxis = k;
  const int a0 = (zaxis + 1) % 3, a1 = (zaxis + 2) % 3;
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  std::vector<cv::Point> corners;
  for (const auto& s : signs) {
    const Eigen::Vector3d p = center + rotation.col(a0) * (s[0] * e[a0]) + rotation.col(a1) * (s[1] * e[a1]);
    corners.push_back(px(p.head<2>()));
  }
  return corners;
}

void drawFootprint(cv::Mat& img, const Projection& px, const mesh::NavigableFootprint& fp) {
  for (int y = 0; y < fp.height; ++y)
    for (int x = 0; x < fp.width; ++x) {
      if (!fp.cells[static_cast<std::size_t>(y) * fp.width + x]) continue;
      const Eigen::Vector2d c0 = fp.origin + Eigen::Vector2d(x, y) * fp.resolution_m;
      const Eigen::Vector2d c1 = c0 + Eigen::Vector2d::Constant(fp.resolution_m);
      cv::rectangle(img, px({c0.x(), c1.y()}), px({c1.x(), c0.y()}), cv::Scalar(215, 240, 215),
                    cv::FILLED);
    }
}

// Walls as thin grey projections of their triangle edges.
void drawWalls(cv::Mat& img, const Projection& px, const mesh::Scene& scene) {
  const auto wall = mesh::findClass("wall");
  for (const auto& inst : scene.instances()) {
    if (!wall || inst.class_id != *wall) continue;
    for (const auto& t : inst.triangles)
      for (int k = 0; k < 3; ++k) {
        const auto& a = inst.vertices[t[k]];
        const auto& c = inst.vertices[t[(k + 1) % 3]];
        cv::line(img, px(a.head<2>().cast<double>()), px(c.head<2>().cast<double>()),
                 cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
      }
  }
}

void drawGroundTruth(cv::Mat& img, const Projection& px, const mesh::GroundTruth& gt) {
  for (const auto& r : gt.rooms) {
    std::vector<cv::Point> poly;
    for (const auto& p : r.polygon) poly.push_back(px(p));
    if (poly.size() < 3) continue;
    const cv::Scalar colour = r.counted ? cv::Scalar(200, 120, 30) : cv::Scalar(170, 170, 170);
    cv::polylines(img, poly, true, colour, 2, cv::LINE_AA);
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : r.polygon) c += p;
    c /= static_cast<double>(r.polygon.size());
    const std::string text = r.label.empty() ? r.name : r.label;
    cv::putText(img, text, px(c), cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
  }
  for (const auto& o : gt.objects)
    cv::polylines(img, boxFootprint(px, o.box.center, o.box.half_extents_m, o.box.rotation), true,
                  classColour(o.class_name), 2, cv::LINE_AA);
  for (const auto& a : gt.adjacency)
    cv::circle(img, px(a.position), 4, a.passable ? cv::Scalar(0, 160, 0) : cv::Scalar(0, 0, 200),
               cv::FILLED, cv::LINE_AA);
  if (gt.start) {
    const Eigen::Vector2d s = gt.start->position.head<2>();
    const Eigen::Vector2d d(std::cos(gt.start->yaw_rad), std::sin(gt.start->yaw_rad));
    cv::circle(img, px(s), 6, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
    cv::arrowedLine(img, px(s), px(s + 0.6 * d), cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }
}

void drawMeshDots(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  for (std::size_t i = 0; i < o.mesh_vertices.size(); ++i) {
    const std::uint16_t c = i < o.mesh_classes.size() ? o.mesh_classes[i] : 0xFFFF;
    const cv::Scalar colour = c >= mesh::classCount() ? cv::Scalar(60, 60, 60) : bgr(mesh::classColor(mesh::ClassId{c}));
    const cv::Point p = px(o.mesh_vertices[i].head<2>().cast<double>());
    if (p.x >= 0 && p.y >= 0 && p.x < img.cols && p.y < img.rows)
      img.at<cv::Vec3b>(p) = cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                                       static_cast<uchar>(colour[2]));
  }
}

// Places as light discs (radius = distance, blended at 25 %) with their edges.
void drawPlaces(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  if (o.places.empty()) return;
  cv::Mat discs = img.clone();
  for (const auto& p : o.places)
    cv::circle(discs, px(p.position.head<2>()), std::max(1, static_cast<int>(p.radius_m * px.scale)),
               roomColour(p.room), cv::FILLED, cv::LINE_AA);
  cv::addWeighted(discs, 0.25, img, 0.75, 0.0, img);
  for (const auto& [a, b] : o.place_edges)
    if (a < o.places.size() && b < o.places.size())
      cv::line(img, px(o.places[a].position.head<2>()), px(o.places[b].position.head<2>()),
               cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  for (const auto& p : o.places)
    cv::circle(img, px(p.position.head<2>()), 2, roomColour(p.room), cv::FILLED, cv::LINE_AA);
}

// Frontier nodes: where the map's free space at the robot's height continues unobserved.
void drawFrontiers(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  for (const auto& f : o.frontiers)
    cv::circle(img, px(f.position.head<2>()), std::max(2, static_cast<int>(f.radius_m * px.scale)),
               cv::Scalar(0, 140, 255), 1, cv::LINE_AA);  // BGR orange
}

void drawPath(cv::Mat& img, const Projection& px, const std::vector<Eigen::Vector2d>& path,
              const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> line;
  for (const auto& p : path) line.push_back(px(p));
  if (line.size() > 1) cv::polylines(img, line, false, colour, thickness, cv::LINE_AA);
}

void drawPlanner(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  drawPath(img, px, o.tour, cv::Scalar(200, 0, 200), 1);
  for (const auto& v : o.viewpoints) {
    const Eigen::Vector2d d(std::cos(v.yaw_rad), std::sin(v.yaw_rad));
    cv::circle(img, px(v.position), 4, cv::Scalar(200, 0, 200), cv::FILLED, cv::LINE_AA);
    cv::arrowedLine(img, px(v.position), px(v.position + 0.4 * d), cv::Scalar(200, 0, 200), 1, cv::LINE_AA);
  }
}

void drawRooms(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  for (const auto& [a, b] : o.room_edges)
    if (a < o.rooms.size() && b < o.rooms.size())
      cv::line(img, px(o.rooms[a].position.head<2>()), px(o.rooms[b].position.head<2>()),
               cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  for (std::size_t i = 0; i < o.rooms.size(); ++i) {
    const cv::Point c = px(o.rooms[i].position.head<2>());
    cv::circle(img, c, 7, roomColour(static_cast<int>(i)), cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, 7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, o.rooms[i].label, c + cv::Point(9, 4), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
}

void drawOverlay(cv::Mat& img, const Projection& px, const PlanOverlay& o) {
  drawMeshDots(img, px, o);
  drawPlaces(img, px, o);
  drawFrontiers(img, px, o);
  for (const auto& b : o.objects)
    cv::polylines(img, boxFootprint(px, b.center, b.half_extents_m, b.rotation), true,
                  classColour(b.class_name), 1, cv::LINE_AA);
  drawPath(img, px, o.trajectory, cv::Scalar(0, 0, 0), 2);
  drawPlanner(img, px, o);
  drawRooms(img, px, o);
}

PlanObject objectBox(const dsg::ObjectNodeAttributes& a) {
  PlanObject b;
  b.class_name = a.name;
  b.center = a.position;
  b.half_extents_m = Eigen::Vector3d::Constant(0.1);
  if (a.bounding_box.type != dsg::BoundingBox::Type::kInvalid) {
    b.center = a.bounding_box.center;
    b.half_extents_m = 0.5 * a.bounding_box.dimensions;
    b.rotation = a.bounding_box.rotation.toRotationMatrix();
    return b;
  }
  const auto it = a.metadata.find(dsg::layout::keys::kAabb);
  if (it != a.metadata.end() && it->is_object() && it->contains("min") && it->contains("max") &&
      (*it)["min"].size() == 3 && (*it)["max"].size() == 3) {
    Eigen::Vector3d lo, hi;
    for (int k = 0; k < 3; ++k) lo[k] = (*it)["min"][k].get<double>(), hi[k] = (*it)["max"][k].get<double>();
    b.center = 0.5 * (lo + hi);
    b.half_extents_m = 0.5 * (hi - lo);
  }
  return b;
}

}  // namespace

PlanOverlay overlayFromDsg(const dsg::SceneGraph& graph) {
  PlanOverlay o;
  if (const auto& m = graph.mesh()) {
    for (std::size_t i = 0; i < m->points.size(); ++i) {
      o.mesh_vertices.push_back(m->points[i].cast<float>());
      o.mesh_classes.push_back(i < m->labels.size() && m->labels[i] < mesh::classCount()
                                   ? static_cast<std::uint16_t>(m->labels[i]) : std::uint16_t{0xFFFF});
    }
  }
  std::map<dsg::NodeId, std::size_t> room_index, place_index;
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kRoomLayer)) {
    const dsg::Node& n = graph.getNode(id);
    const auto* s = n.as<dsg::SemanticNodeAttributes>();
    room_index[id] = o.rooms.size();
    o.rooms.push_back({n.attributes().position, s ? s->name : std::string()});
  }
  for (const auto& e : graph.intraLayerEdges(dsg::layout::kRoomLayer))
    o.room_edges.emplace_back(room_index.at(e.lo), room_index.at(e.hi));
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    const dsg::Node& n = graph.getNode(id);
    const auto* p = n.as<dsg::PlaceNodeAttributes>();
    PlanPlace pp{n.attributes().position, p ? p->distance : 0.0, -1};
    if (const auto parent = n.parent(); parent && room_index.count(*parent))
      pp.room = static_cast<int>(room_index.at(*parent));
    place_index[id] = o.places.size();
    o.places.push_back(pp);
  }
  for (const auto& e : graph.intraLayerEdges(dsg::layout::kPlaceLayer))
    o.place_edges.emplace_back(place_index.at(e.lo), place_index.at(e.hi));
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kFrontierLayer)) {
    const dsg::Node& n = graph.getNode(id);
    const auto* p = n.as<dsg::PlaceNodeAttributes>();
    o.frontiers.push_back({n.attributes().position, p ? p->distance : 0.0, -1});
  }
  std::vector<std::pair<std::int64_t, Eigen::Vector2d>> keyframes;
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kObjectLayer)) {
    const dsg::Node& n = graph.getNode(id);
    if (const auto* a = n.as<dsg::ObjectNodeAttributes>()) o.objects.push_back(objectBox(*a));
    if (const auto* a = n.as<dsg::AgentNodeAttributes>())
      keyframes.emplace_back(a->timestamp_ns, a->position.head<2>());
  }
  std::stable_sort(keyframes.begin(), keyframes.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& k : keyframes) o.trajectory.push_back(k.second);
  return o;
}

double planScale(double pixels_per_m, double width_m, double height_m) {
  const double longer = std::max({width_m, height_m, 1e-6});
  return std::clamp(pixels_per_m, kPlanMinSidePx / longer, kPlanMaxSidePx / longer);
}

void writePlanImage(const mesh::Scene& scene, const std::filesystem::path& png,
                    double pixels_per_m, const PlanOverlay* overlay) {
  const Eigen::AlignedBox3f b = scene.bounds();
  const double margin = 0.5;
  Projection px;
  px.lo = b.min().head<2>().cast<double>() - Eigen::Vector2d::Constant(margin);
  px.hi = b.max().head<2>().cast<double>() + Eigen::Vector2d::Constant(margin);
  px.scale = planScale(pixels_per_m, px.hi.x() - px.lo.x(), px.hi.y() - px.lo.y());
  const int w = std::max(1, static_cast<int>(std::ceil((px.hi.x() - px.lo.x()) * px.scale)));
  const int h = std::max(1, static_cast<int>(std::ceil((px.hi.y() - px.lo.y()) * px.scale)));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  drawFootprint(img, px, scene.ground_truth.footprint);
  drawWalls(img, px, scene);
  drawGroundTruth(img, px, scene.ground_truth);
  if (overlay) drawOverlay(img, px, *overlay);
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error(png.string() + ": PNG encoding failed");
  core::writeFileAtomic(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace dsgx::app
