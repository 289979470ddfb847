#include "clearway/road/query.hpp"

#include <algorithm>
#include <cmath>

#include "clearway/math/to_int.hpp"

namespace cw::road {

const Cubic* CubicProfile::at(double s) const {
  if (pieces.empty() || s < pieces.front().s0) return pieces.empty() ? nullptr : &pieces.front();
  const auto it =
      std::upper_bound(pieces.begin(), pieces.end(), s, [](double v, const Cubic& c) { return v < c.s0; });
  return &*(it - 1);
}

const Lane* LaneSection::lane(int id) const {
  if (id == 0) return &center;
  const std::vector<Lane>& side = id > 0 ? left : right;
  const std::size_t i = static_cast<std::size_t>(std::abs(id)) - 1;
  if (i < side.size() && side[i].id == id) return &side[i];
  for (const Lane& l : side) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

int RoadNetwork::road_index(const std::string& id) const {
  for (std::size_t i = 0; i < roads.size(); ++i) {
    if (roads[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

double Road::geometry_length() const {
  double sum = 0;
  for (const Geometry& g : geometry) sum += g.length;
  return sum;
}

std::size_t geometry_at(const Road& road, double s) {
  const auto& g = road.geometry;
  if (g.size() <= 1) return 0;
  const auto it =
      std::upper_bound(g.begin(), g.end(), s, [](double v, const Geometry& x) { return v < x.s; });
  return it == g.begin() ? 0 : static_cast<std::size_t>(it - g.begin()) - 1;
}

std::size_t section_at(const Road& road, double s) {
  const auto& secs = road.sections;
  if (secs.size() <= 1) return 0;
  const auto it =
      std::upper_bound(secs.begin(), secs.end(), s, [](double v, const LaneSection& x) { return v < x.s0; });
  return it == secs.begin() ? 0 : static_cast<std::size_t>(it - secs.begin()) - 1;
}

double lane_width(const Lane& lane, double s) {
  return std::max(0.0, lane.width.eval(s));
}

bool lane_edges(const Road& road, std::size_t section, int id, double s, double& t_inner, double& t_outer) {
  if (section >= road.sections.size()) return false;
  const LaneSection& sec = road.sections[section];
  double t = road.lane_offset.eval(s);
  t_inner = t_outer = t;
  if (id == 0) return true;
  const std::vector<Lane>& side = id > 0 ? sec.left : sec.right;
  const double sign = id > 0 ? 1.0 : -1.0;
  for (const Lane& l : side) {
    t_inner = t;
    t += sign * lane_width(l, s);
    if (l.id == id) {
      t_outer = t;
      return true;
    }
  }
  return false;
}

namespace {

// A profile whose eval(s) is the same bits at every finite s: a + ds·(b + ds·(c + ds·d)) with
// b = c = d = 0 is a + (±0), which is a for a ≠ 0. For a = 0 the sum's zero can take its sign from ds,
// so it only counts as constant with `zero_ok`, as for widths, whose max(0, ·) makes either zero +0.
bool constant_profile(const CubicProfile& p, bool zero_ok) {
  if (p.pieces.empty()) return true;  // 0.0
  if (p.pieces.size() != 1) return false;
  const Cubic& c = p.pieces.front();
  return c.b == 0.0 && c.c == 0.0 && c.d == 0.0 && std::isfinite(c.a) && (zero_ok || c.a != 0.0);
}

}  // namespace

bool lane_edges_constant(const Road& road, std::size_t section, int id) {
  if (section >= road.sections.size() || !constant_profile(road.lane_offset, false)) return false;
  const LaneSection& sec = road.sections[section];
  const std::vector<Lane>& side = id > 0 ? sec.left : sec.right;
  for (const Lane& l : side) {
    if (!constant_profile(l.width, true)) return false;
    if (l.id == id) return true;
  }
  return id == 0;
}

void road_extent(const Road& road, double s, double& t_min, double& t_max) {
  t_min = t_max = road.lane_offset.eval(s);
  if (road.sections.empty()) return;
  const LaneSection& sec = road.sections[section_at(road, s)];
  for (const Lane& l : sec.left) t_max += lane_width(l, s);
  for (const Lane& l : sec.right) t_min -= lane_width(l, s);
}

LaneHit lane_at(const Road& road, double s, double t) {
  LaneHit hit;
  if (road.sections.empty()) return hit;
  hit.section = section_at(road, s);
  const LaneSection& sec = road.sections[hit.section];
  const double t0 = road.lane_offset.eval(s);
  const bool left = t >= t0;
  const std::vector<Lane>& side = left ? sec.left : sec.right;
  const double sign = left ? 1.0 : -1.0;
  double edge = t0;
  for (const Lane& l : side) {
    const double w = lane_width(l, s);
    const double next = edge + sign * w;
    if (w > 0 && sign * (t - edge) >= 0 && sign * (t - next) < 0) {
      hit.lane = l.id;
      hit.t_inner = edge;
      hit.t_outer = next;
      return hit;
    }
    edge = next;
  }
  return hit;
}

std::vector<glm::dvec3> lane_centre(const Road& road, std::size_t section, int id, double step) {
  std::vector<glm::dvec3> out;
  if (section >= road.sections.size() || !(step > 0)) return out;
  const LaneSection& sec = road.sections[section];
  const double s1 = std::min(sec.s1, road.length);
  const int n = math::ceil_to_int((s1 - sec.s0) / step, 1, 1 << 24);
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double s = sec.s0 + (s1 - sec.s0) * i / n;
    double ti = 0, to = 0;
    if (!lane_edges(road, section, id, s, ti, to)) return {};
    out.push_back(pose_at(road, s, 0.5 * (ti + to)).position);
  }
  return out;
}

}  // namespace cw::road
