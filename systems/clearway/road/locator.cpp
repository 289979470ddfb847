#include "clearway/road/locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "clearway/math/to_int.hpp"
#include "clearway/road/query.hpp"

namespace cw::road {

namespace {

// The extent of the road's lanes either side of the reference line at s (m, ≥ 0), capped at kMaxReach:
// no real road is wider, and the cap bounds the grid on absurd lane widths.
constexpr double kMaxReach = 500.0;
double reach_at(const Road& r, double s) {
  double t_min = 0, t_max = 0;
  road_extent(r, s, t_min, t_max);
  return std::min(std::max({std::abs(t_min), std::abs(t_max), 0.0}), kMaxReach);
}

// Largest number of (cell, chord) entries: the cell size grows until the grid fits.
constexpr double kMaxEntries = 1.6e7;

// Largest number of grid cells (memory bound: 4 bytes each plus the chord lists).
constexpr double kMaxCells = 4e6;

// Most chords for a whole network: 2^20 (about 150 MB with their boxes) samples 2,000 km of road every 2 m.
// A network with more samples gets proportionally longer chords: Newton still refines from them, only its
// start is rougher.
constexpr double kMaxChords = 1 << 20;

// Chord length on geometry `g` for a nominal `sample_step`: short enough on curves that the sagitta
// (L²κ/8) stays below 5 cm, so the nearest chord starts Newton in the right basin.
double chord_step(const Geometry& g, double sample_step) {
  double step = sample_step;
  const double k = std::max(std::abs(g.k0), std::abs(g.k1));
  if (g.kind == GeometryKind::arc || g.kind == GeometryKind::spiral) {
    if (k > 0) step = std::min(step, std::sqrt(8 * 0.05 / k));
  } else if (g.kind != GeometryKind::line) {
    step = std::min(step, 1.0);
  }
  return step;
}

}  // namespace

RoadLocator::RoadLocator(const RoadNetwork& net, double sample_step, double margin)
    : net_(&net), margin_(margin) {
  sample_step = std::max(sample_step, 0.05);
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> boxes;
  double samples = 0;
  for (const Road& r : net.roads) {
    for (const Geometry& g : r.geometry) samples += std::max(1.0, std::ceil(g.length / chord_step(g, sample_step)));
  }
  // Above kMaxChords every geometry's chord count shrinks by the same factor (and stays at least 1).
  const double thin = samples > kMaxChords ? kMaxChords / samples : 1.0;
  double bx0 = std::numeric_limits<double>::max(), by0 = bx0, bx1 = -bx0, by1 = -bx0;
  for (std::size_t ri = 0; ri < net.roads.size(); ++ri) {
    const Road& r = net.roads[ri];
    for (const Geometry& g : r.geometry) {
      const int n = math::floor_to_int(std::ceil(g.length / chord_step(g, sample_step)) * thin, 1, 1 << 22);
      RefPoint prev = g.eval(0);
      double prev_reach = reach_at(r, g.s);
      for (int i = 1; i <= n; ++i) {
        const double ds = g.length * i / n;
        const RefPoint p = g.eval(ds);
        const double reach = reach_at(r, g.s + ds);
        const double grow = std::max(prev_reach, reach) + margin_ + 0.05;
        const double s0 = g.s + g.length * (i - 1) / n, s1 = g.s + ds;
        const double ex = p.x - prev.x, ey = p.y - prev.y;
        boxes.push_back({std::min(prev.x, p.x) - grow, std::min(prev.y, p.y) - grow,
                         std::max(prev.x, p.x) + grow, std::max(prev.y, p.y) + grow});
        const Box& b = boxes.back();
        constexpr double kSlack = 1e-6;  // the reject box must not cut a point that d² ≤ reach² keeps
        const Chord c{b.x0 - kSlack,
                      b.y0 - kSlack,
                      b.x1 + kSlack,
                      b.y1 + kSlack,
                      prev.x,
                      prev.y,
                      ex,
                      ey,
                      ex * ex + ey * ey,
                      s0,
                      s1 - s0,
                      grow,
                      grow * grow,
                      static_cast<int>(ri)};
        bx0 = std::min(bx0, boxes.back().x0);
        by0 = std::min(by0, boxes.back().y0);
        bx1 = std::max(bx1, boxes.back().x1);
        by1 = std::max(by1, boxes.back().y1);
        chords_.push_back(c);
        prev = p;
        prev_reach = reach;
      }
    }
  }
  if (chords_.empty()) return;
  // Cells about a third of a chord's box on a side: a query then reads the chords within about the reach
  // of the point, not of its whole cell (the answer does not depend on the cell size, only the cost).
  const double area = (bx1 - bx0) * (by1 - by0);
  double side = 0;
  for (const Box& b : boxes) side += 0.5 * ((b.x1 - b.x0) + (b.y1 - b.y0));
  cell_ = std::max({cell_, side / static_cast<double>(boxes.size()) / 3.0, std::sqrt(area / kMaxCells)});
  // Ends: once the cell is wider than every box each box counts 4, which the bound always admits.
  const double max_entries = std::max(kMaxEntries, 4.0 * static_cast<double>(boxes.size()));
  for (;;) {
    double entries = 0;
    for (const Box& b : boxes)
      entries += (std::floor((b.x1 - b.x0) / cell_) + 2) * (std::floor((b.y1 - b.y0) / cell_) + 2);
    if (entries <= max_entries) break;
    cell_ *= 2;
  }
  min_x_ = bx0;
  min_y_ = by0;
  // At most kMaxCells cells in all (the cell side is at least √(area / kMaxCells)).
  nx_ = math::ceil_to_int((bx1 - bx0) / cell_, 1, 1 << 30);
  ny_ = math::ceil_to_int((by1 - by0) / cell_, 1, 1 << 30);
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> counts(cells + 1, 0);
  auto cell_range = [&](const Box& b, int& i0, int& j0, int& i1, int& j1) {
    i0 = math::clamp_to_int((b.x0 - min_x_) / cell_, 0, nx_ - 1);
    i1 = math::clamp_to_int((b.x1 - min_x_) / cell_, 0, nx_ - 1);
    j0 = math::clamp_to_int((b.y0 - min_y_) / cell_, 0, ny_ - 1);
    j1 = math::clamp_to_int((b.y1 - min_y_) / cell_, 0, ny_ - 1);
  };
  for (const Box& b : boxes) {
    int i0, j0, i1, j1;
    cell_range(b, i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) ++counts[static_cast<std::size_t>(j) * nx_ + i + 1];
    }
  }
  for (std::size_t i = 1; i <= cells; ++i) counts[i] += counts[i - 1];
  cell_start_ = counts;
  cell_chords_.resize(counts[cells]);
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    int i0, j0, i1, j1;
    cell_range(boxes[b], i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i)
        cell_chords_[counts[static_cast<std::size_t>(j) * nx_ + i]++] = static_cast<std::uint32_t>(b);
    }
  }
}

RefPoint RoadLocator::reference(int road, double s) const {
  return reference_at(net_->roads[static_cast<std::size_t>(road)], s);
}

void RoadLocator::refine(int road, double s, double x, double y, const double* z, RoadCoord& c,
                         RoadFrame* frame) const {
  const Road& r = net_->roads[static_cast<std::size_t>(road)];
  RefPoint p{};
  double along = 0, across = 0;
  for (int iter = 0; iter < 12; ++iter) {
    p = reference(road, s);
    const double tx = std::cos(p.hdg), ty = std::sin(p.hdg);
    const double dx = x - p.x, dy = y - p.y;
    along = dx * tx + dy * ty;
    across = -dx * ty + dy * tx;
    double denom = 1.0 - p.curvature * across;
    if (denom < 0.2) denom = 0.2;  // near the centre of curvature: damp instead of overshooting
    const double next = std::clamp(s + along / denom, 0.0, r.length);
    const double step = next - s;
    s = next;
    if (std::abs(step) < 1e-10) break;
  }
  p = reference(road, s);
  const double tx = std::cos(p.hdg), ty = std::sin(p.hdg);
  const double dx = x - p.x, dy = y - p.y;
  along = dx * tx + dy * ty;
  across = -dx * ty + dy * tx;
  const double phi = r.superelevation.eval(s);
  const double cphi = std::cos(phi);
  c.road = road;
  c.s = s;
  c.t = std::abs(cphi) > 1e-6 ? across / cphi : across;
  double t_min = 0, t_max = 0;
  road_extent(r, s, t_min, t_max);
  const double lateral = std::max({0.0, t_min - c.t, c.t - t_max}) * std::abs(cphi);
  c.outside = lateral + (std::abs(along) > 1e-6 ? std::abs(along) : 0.0);
  if (!z && !frame) {
    c.dz = 0.0;
    return;
  }
  // The surface height, as pose_at(r, s, t) computes it (s lies in [0, length] already).
  const double sphi = std::sin(phi);
  const double height = r.elevation.eval(s) + c.t * sphi;
  c.dz = z ? *z - height : 0.0;
  if (frame) {
    const double lat = c.t * cphi;
    frame->position = {p.x - ty * lat, p.y + tx * lat, height};
    frame->cos_heading = tx;
    frame->sin_heading = ty;
    frame->cos_roll = cphi;
    frame->sin_roll = sphi;
  }
}

bool RoadLocator::query(double x, double y, const double* z, RoadCoord& out, RoadFrame* frame,
                        double* clear) const {
  if (clear) *clear = 0;
  if (chords_.empty() || !std::isfinite(x) || !std::isfinite(y)) return false;
  const double fi = (x - min_x_) / cell_, fj = (y - min_y_) / cell_;
  if (fi < 0 || fj < 0 || fi >= nx_ || fj >= ny_) return false;
  const std::size_t cell = static_cast<std::size_t>(fj) * nx_ + static_cast<std::size_t>(fi);
  // Nearest chord per road (few roads meet in one cell: a small fixed array, no allocation).
  constexpr int kMaxRoads = 16;
  int roads[kMaxRoads];
  double best_d2[kMaxRoads], best_s[kMaxRoads];
  int found = 0;
  // For `clear`: the least distance a chord is out of reach (a lower bound), and the most one of the
  // first road's chords is within it.
  double far = std::numeric_limits<double>::max(), within = 0;
  for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const Chord& c = chords_[cell_chords_[k]];
    if (x < c.bx0 || x > c.bx1 || y < c.by0 || y > c.by1) {
      if (clear) far = std::min(far, std::max({c.bx0 - x, x - c.bx1, c.by0 - y, y - c.by1}));
      continue;
    }
    const double ex = c.ex, ey = c.ey;
    const double len2 = c.len2;
    double u = len2 > 0 ? ((x - c.x0) * ex + (y - c.y0) * ey) / len2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const double px = c.x0 + u * ex - x, py = c.y0 + u * ey - y;
    const double d2 = px * px + py * py;
    if (d2 > c.reach2) {  // outside this chord's lanes plus margin: cannot be the answer
      if (clear) far = std::min(far, std::sqrt(d2) - c.reach);
      continue;
    }
    if (clear && (found == 0 || c.road == roads[0])) within = std::max(within, c.reach - std::sqrt(d2));
    const double s = c.s0 + u * c.ds;
    int slot = -1;
    for (int i = 0; i < found; ++i) {
      if (roads[i] == c.road) slot = i;
    }
    if (slot < 0) {
      if (found == kMaxRoads) {
        // Replace the farthest road.
        slot = 0;
        for (int i = 1; i < found; ++i) {
          if (best_d2[i] > best_d2[slot]) slot = i;
        }
        if (best_d2[slot] <= d2) continue;
      } else {
        slot = found++;
      }
      roads[slot] = c.road;
      best_d2[slot] = d2;
      best_s[slot] = s;
    } else if (d2 < best_d2[slot]) {
      best_d2[slot] = d2;
      best_s[slot] = s;
    }
  }
  // Refine the nearest reference lines first (insertion sort of at most 16). Chord distance is |t| to
  // within the chords' 5 cm sagitta, so once a road contains the point (and matches z within 0.5 m), the
  // farther ones could only win the |t| tie-break by centimetres: stop there.
  int order[kMaxRoads];
  for (int i = 0; i < found; ++i) {
    int k = i;
    while (k > 0 && best_d2[order[k - 1]] > best_d2[i]) {
      order[k] = order[k - 1];
      --k;
    }
    order[k] = i;
  }
  bool have = false;
  for (int oi = 0; oi < found; ++oi) {
    const int i = order[oi];
    if (have && out.outside == 0 && std::abs(out.dz) <= 0.5) break;
    RoadCoord c;
    RoadFrame f;
    refine(roads[i], best_s[i], x, y, z, c, frame ? &f : nullptr);
    if (c.outside > margin_ + 1e-6) continue;
    const bool better =
        !have || c.outside < out.outside - 1e-9 ||
        (std::abs(c.outside - out.outside) <= 1e-9 &&
         (std::abs(c.dz) < std::abs(out.dz) - 1e-6 ||
          (std::abs(std::abs(c.dz) - std::abs(out.dz)) <= 1e-6 && std::abs(c.t) < std::abs(out.t))));
    if (better) {
      out = c;
      if (frame) *frame = f;
      have = true;
    }
  }
  if (clear && have && found == 1) {
    // Leaving the cell brings in chords that were never looked at. The µm covers rounding.
    const double border = cell_ * std::min({fi - std::floor(fi), std::floor(fi) + 1 - fi, fj - std::floor(fj),
                                            std::floor(fj) + 1 - fj});
    *clear = std::max(0.0, std::min({far, within, border}) - 1e-6);
  }
  return have;
}

bool RoadLocator::project(double x, double y, RoadCoord& out) const {
  return query(x, y, nullptr, out, nullptr, nullptr);
}

bool RoadLocator::project(double x, double y, double z, RoadCoord& out) const {
  return query(x, y, &z, out, nullptr, nullptr);
}

bool RoadLocator::project(double x, double y, double z, RoadCoord& out, RoadFrame& frame) const {
  return query(x, y, &z, out, &frame, nullptr);
}

bool RoadLocator::project(double x, double y, double z, RoadCoord& out, RoadFrame& frame,
                          double& clear) const {
  return query(x, y, &z, out, &frame, &clear);
}

bool RoadLocator::reproject(const RoadCoord& near, double x, double y, double z, RoadCoord& out,
                            RoadFrame& frame) const {
  if (near.road < 0 || static_cast<std::size_t>(near.road) >= net_->roads.size() || !std::isfinite(x) ||
      !std::isfinite(y))
    return false;
  RoadCoord c;
  RoadFrame f;
  refine(near.road, near.s, x, y, &z, c, &f);
  if (c.outside > margin_ + 1e-6) return false;
  out = c;
  frame = f;
  return true;
}

bool locate_lane(const RoadLocator& locator, const RoadNetwork& net, const glm::dvec3& engine_point,
                 double max_outside, LanePosition& out) {
  const glm::dvec3 q = from_engine(engine_point);
  RoadCoord rc;
  if (!locator.project(q.x, q.y, q.z, rc) || rc.outside > max_outside) return false;
  const Road& r = net.roads[static_cast<std::size_t>(rc.road)];
  const LaneHit hit = lane_at(r, rc.s, rc.t);
  if (hit.lane == 0) return false;
  out = LanePosition{rc.road, static_cast<int>(hit.section), hit.lane, rc.s};
  return true;
}

}  // namespace cw::road
