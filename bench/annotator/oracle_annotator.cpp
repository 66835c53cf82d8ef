#include "annotator/oracle_annotator.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace pcan::annotator {

double iou(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.empty() && b.empty()) return 1;
  std::size_t common = 0;
  for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++common, ++i, ++j;
    }
  }
  return static_cast<double>(common) / static_cast<double>(a.size() + b.size() - common);
}

double RoomRecord::meanIou() const {
  if (objects.empty()) return 0;
  double sum = 0;
  for (const ObjectRecord& o : objects) sum += o.finalIou;
  return sum / static_cast<double>(objects.size());
}

int RoomRecord::totalActions() const {
  int sum = roomActions;
  for (const ObjectRecord& o : objects) sum += o.cost;
  return sum;
}

namespace {

using selection::CombineMode;

constexpr std::size_t kMostToFit = 60000;  // larger selections are walls and floors: no shape to fit

std::vector<std::uint32_t> minus(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// At most `most` of `ids`, evenly spread: what the oracle looks at to aim (its eyes, not a selection).
std::vector<std::uint32_t> sample(const std::vector<std::uint32_t>& ids, std::size_t most = 4096) {
  if (ids.size() <= most) return ids;
  std::vector<std::uint32_t> out;
  out.reserve(most);
  for (std::size_t k = 0; k < most; ++k) out.push_back(ids[k * ids.size() / most]);
  return out;
}

Eigen::Vector3d at(const core::PointCloud& c, std::uint32_t i) {
  return c.globalPosition(i);
}

Eigen::Vector3d centroid(const core::PointCloud& c, const std::vector<std::uint32_t>& ids) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t i : ids) sum += at(c, i);
  return sum / static_cast<double>(std::max<std::size_t>(1, ids.size()));
}

// The point of `ids` a person would click: the one nearest their middle.
std::uint32_t middleOf(const core::PointCloud& c, const std::vector<std::uint32_t>& ids) {
  const std::vector<std::uint32_t> s = sample(ids);
  const Eigen::Vector3d m = centroid(c, s);
  return *std::min_element(s.begin(), s.end(), [&](std::uint32_t a, std::uint32_t b) {
    return (at(c, a) - m).squaredNorm() < (at(c, b) - m).squaredNorm();
  });
}

// The scan that saw most of `ids`.
std::size_t mostSeenBy(const core::Dataset& d, const std::vector<std::uint32_t>& ids) {
  std::vector<std::size_t> count(std::max<std::size_t>(1, d.maps.size()), 0);
  for (std::uint32_t i : sample(ids)) ++count[d.cloud.hasScanGrid() ? d.cloud.scanIndex[i] : 0];
  return static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
}

// A view from that scan's position towards the part, wide enough to show it: where a person
// would move the camera to draw around it.
selection::Camera viewOf(const core::Dataset& d, const std::vector<std::uint32_t>& ids) {
  const std::size_t map = mostSeenBy(d, ids);
  const Eigen::Vector3d eye =
      d.maps.empty() ? centroid(d.cloud, ids) + Eigen::Vector3d(0, 0, 3) : d.maps[map].viewpoint;
  Eigen::Vector3d target = centroid(d.cloud, sample(ids));
  if ((target - eye).norm() < 0.2) target = eye + Eigen::Vector3d(1, 0, 0);
  return selection::Camera::lookingAt(eye, target, 100, 1600, 1000, 0.05, 100);
}

// Where `camera` shows `ids` (a sample of them): their pixels inside the viewport.
std::vector<Eigen::Vector2d> onScreen(const core::PointCloud& c, const selection::Camera& camera,
                                      const std::vector<std::uint32_t>& ids) {
  const selection::Projector projector(camera, c);
  std::vector<Eigen::Vector2d> p;
  for (std::uint32_t i : sample(ids)) {
    const auto s = projector.project(c.positions[i]);
    if (s && s->x >= 0 && s->y >= 0 && s->x < camera.width && s->y < camera.height) p.emplace_back(s->x, s->y);
  }
  return p;
}

// The outline a person draws around what they see of a part (its pixels `p`): the convex hull
// (Andrew's monotone chain), or the two corners of the bounding box.
std::vector<Eigen::Vector2d> outlineOf(std::vector<Eigen::Vector2d> p, bool rectangle) {
  if (p.size() < 3) return {};
  if (rectangle) {
    Eigen::Vector2d lo = p[0], hi = p[0];
    for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    return {lo - Eigen::Vector2d(2, 2), hi + Eigen::Vector2d(2, 2)};
  }
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The stroke a person paints along a part (its pixels `p`): through its middle along its
// longest extent on screen, as wide as it is across.
bool strokeOver(const std::vector<Eigen::Vector2d>& p, std::vector<Eigen::Vector2d>& path, double& radiusPx) {
  if (p.size() < 3) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<double>(p.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : p) cov += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d along = eig.eigenvectors().col(1), across = eig.eigenvectors().col(0);
  double lo = 0, hi = 0, wide = 0;
  for (const auto& q : p) {
    lo = std::min(lo, (q - mean).dot(along));
    hi = std::max(hi, (q - mean).dot(along));
    wide = std::max(wide, std::abs((q - mean).dot(across)));
  }
  radiusPx = std::max(3.0, wide);
  path = {mean + lo * along, mean, mean + hi * along};
  return true;
}

// Every action the tool set has, aimed at `part` (what is missing, to add; or what should not be
// selected, to take out).
std::vector<Action> aimedAt(const AnnotatorTools& tools, const std::vector<std::uint32_t>& part, CombineMode mode) {
  const core::Dataset& d = tools.dataset();
  const core::PointCloud& c = d.cloud;
  std::vector<Action> out;
  if (part.empty()) return out;
  const std::uint32_t seed = middleOf(c, part);
  const auto add = [&](Action a) {
    a.mode = mode;
    if (tools.allows(a.kind)) out.push_back(std::move(a));
  };
  Action click;
  click.kind = ActionKind::PointClick;
  click.point = seed;
  if (part.size() <= 3) add(click);
  for (document::OneClick kind : {document::OneClick::SmoothSurface, document::OneClick::WholeObject}) {
    Action a;
    a.kind = ActionKind::OneClick;
    a.point = seed;
    a.oneClick = kind;
    add(a);
  }
  if (c.hasScanGrid() && !d.maps.empty()) {
    const std::size_t map = c.scanIndex[seed];
    const std::uint32_t pixel = c.row[seed] * d.maps[map].cols + c.col[seed];
    for (const auto& [similarity, thresholds] :
         {std::pair{selection::Similarity::Normal, std::vector<double>{2, 4, 7, 10, 15, 20, 30, 45}},
          std::pair{selection::Similarity::Colour, std::vector<double>{8, 15, 25, 40, 60}}}) {
      for (double t : thresholds) {
        Action a;
        a.kind = ActionKind::RegionGrow;
        a.map = map;
        a.pixel = pixel;
        a.similarity = similarity;
        a.threshold = t;
        add(a);
      }
    }
  }
  double reach = 0;
  for (std::uint32_t i : sample(part, 1024)) reach = std::max(reach, (at(c, i) - at(c, seed)).norm());
  for (double share : {0.5, 1.0}) {
    Action a;
    a.kind = ActionKind::Sphere;
    a.point = seed;
    a.radius = std::max(0.02, reach * share);
    add(a);
  }
  const selection::Camera camera = viewOf(d, part);
  const std::vector<Eigen::Vector2d> seen = onScreen(c, camera, part);
  for (ActionKind kind : {ActionKind::Rectangle, ActionKind::Lasso}) {
    Action a;
    a.kind = kind;
    a.camera = camera;
    a.outline = outlineOf(seen, kind == ActionKind::Rectangle);
    if (!a.outline.empty()) add(a);
  }
  Action brush;
  brush.kind = ActionKind::Brush;
  brush.camera = camera;
  if (strokeOver(seen, brush.outline, brush.brushPx)) add(brush);
  const std::uint32_t group = tools.annotation().pointGroups()[seed];
  if (group != core::kNoGroup) {  // a plane detection's group, or another object's
    Action pick;
    pick.kind = ActionKind::GroupClick;
    pick.point = seed;
    add(pick);
  }
  return out;
}

std::string objectName(const SimulatedRoom& room, std::int32_t index) {
  return index < 0 ? "no object" : room.objects[static_cast<std::size_t>(index)].name;
}

}  // namespace

core::Result<RoomRecord> annotateRoom(const SimulatedRoom& room, AnnotatorTools& tools,
                                      const OracleSettings& settings) {
  RoomRecord record;
  const std::size_t n = room.objects.size();
  double doneIou = 0;  // the sum of the labelled objects' IoU
  int spent = 0;
  // With plane detection at hand a person starts with it: every wall, the floor and the ceiling
  // become groups to pick.
  if (tools.allows(ActionKind::DetectPlanes)) {
    Action detect;
    detect.kind = ActionKind::DetectPlanes;
    if (auto st = tools.perform(detect); !st) return st.error();
    record.roomActions += actionCost(detect.kind);
    spent += actionCost(detect.kind);
    record.curve.emplace_back(spent, 0.0);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const TrueObject& object = room.objects[k];
    ObjectRecord o;
    o.name = object.name;
    o.className = object.className;
    o.points = object.points.size();
    const double secondsBefore = tools.computeSeconds();
    const auto note = [&](ActionKind kind, double now) {
      o.actions.push_back(kind);
      o.iouAfter.push_back(now);
      o.cost += actionCost(kind);
      spent += actionCost(kind);
      record.curve.emplace_back(spent, (doneIou + now) / static_cast<double>(n));
    };
    double now = iou(tools.selection(), object.points);
    int selections = 0;
    while (now < settings.goal && selections < settings.maxActions) {
      const std::vector<std::uint32_t>& s = tools.selection();
      std::vector<Action> candidates = aimedAt(tools, minus(object.points, s), CombineMode::Add);
      const std::vector<Action> out = aimedAt(tools, minus(s, object.points), CombineMode::Subtract);
      candidates.insert(candidates.end(), out.begin(), out.end());
      if (tools.allows(ActionKind::Complete) && tools.dataset().maps.size() > 1 && !s.empty()) {
        Action complete;
        complete.kind = ActionKind::Complete;
        candidates.push_back(complete);
      }
      if (tools.allows(ActionKind::FitShape) && s.size() >= 20 && s.size() <= kMostToFit) {
        Action fit;
        fit.kind = ActionKind::FitShape;
        candidates.push_back(fit);
      }
      double best = now;
      const Action* chosen = nullptr;
      for (const Action& a : candidates) {
        auto seen = tools.preview(a);
        if (!seen) continue;
        const double v = iou(seen.value(), object.points);
        if (v > best + 1e-4) best = v, chosen = &a;
      }
      if (!chosen) break;  // nothing the tools offer brings it closer
      const int moves = tools.counts()[static_cast<std::size_t>(ActionKind::CameraMove)];
      if (auto st = tools.perform(*chosen); !st) return st.error();
      ++selections;
      // The view moved to draw there: an action of its own, before the outline.
      if (tools.counts()[static_cast<std::size_t>(ActionKind::CameraMove)] > moves) note(ActionKind::CameraMove, now);
      now = iou(tools.selection(), object.points);
      note(chosen->kind, now);
    }
    // What made it hard, seen before it goes into its group.
    const std::vector<std::uint32_t>& s = tools.selection();
    const std::vector<std::uint32_t> missed = minus(object.points, s), extra = minus(s, object.points);
    o.missing = static_cast<double>(missed.size()) / static_cast<double>(object.points.size());
    o.extra = s.empty() ? 0 : static_cast<double>(extra.size()) / static_cast<double>(s.size());
    std::map<std::int32_t, std::size_t> from;
    for (std::uint32_t i : extra) ++from[room.objectOfPoint[i]];
    if (!from.empty()) {
      o.extraFrom = objectName(room, std::max_element(from.begin(), from.end(), [](const auto& a, const auto& b) {
                                       return a.second < b.second;
                                     })->first);
    }
    o.iou = now;
    if (!s.empty()) {
      Action label;
      label.kind = tools.allows(ActionKind::Label) ? ActionKind::Label : ActionKind::NameGroup;
      label.label = object.className;
      if (auto st = tools.perform(label); !st) return st.error();
      o.group = tools.lastGroup();
      note(label.kind, now);
    }
    doneIou += now;
    o.seconds = tools.computeSeconds() - secondsBefore;
    record.objects.push_back(std::move(o));
  }
  // Each object's group at the end (later labels may have taken points from it).
  const auto& pointGroup = tools.annotation().pointGroups();
  std::map<std::uint32_t, std::vector<std::uint32_t>> members;
  for (std::uint32_t i = 0; i < pointGroup.size(); ++i) {
    if (pointGroup[i] != core::kNoGroup) members[pointGroup[i]].push_back(i);
  }
  for (std::size_t k = 0; k < n; ++k) {
    ObjectRecord& o = record.objects[k];
    if (o.group != core::kNoGroup) o.finalIou = iou(members[o.group], room.objects[k].points);
  }
  record.computeSeconds = tools.computeSeconds();
  record.previewSeconds = tools.previewSeconds();
  return record;
}

}  // namespace pcan::annotator
