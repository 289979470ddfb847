#include "clearway/road/surface.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/road/query.hpp"

namespace cw::road {

namespace {

// The frame of a cross-section at s: reference point, elevation, slope and roll.
struct Section {
  RefPoint ref;
  double z, dz, phi;
};

Section section_frame(const Road& r, double s) {
  return {reference_at(r, s), r.elevation.eval(s), r.elevation.slope(s), r.superelevation.eval(s)};
}

glm::dvec3 point_at(const Section& f, double t) {
  const double c = std::cos(f.phi);
  return {f.ref.x - std::sin(f.ref.hdg) * t * c, f.ref.y + std::cos(f.ref.hdg) * t * c,
          f.z + t * std::sin(f.phi)};
}

// Surface normal (inertial): along-s tangent × across-t direction.
glm::dvec3 normal_at(const Section& f) {
  const glm::dvec3 along(std::cos(f.ref.hdg), std::sin(f.ref.hdg), f.dz);
  const glm::dvec3 across(-std::sin(f.ref.hdg) * std::cos(f.phi), std::cos(f.ref.hdg) * std::cos(f.phi),
                          std::sin(f.phi));
  return glm::normalize(glm::cross(along, across));
}

glm::vec3 engine_normal(const glm::dvec3& n) {
  return glm::vec3(to_engine(n));
}

// Appends the quad (a0, a1 at sample i; b0, b1 at sample i+1) as two triangles, counter-clockwise seen from
// the side the normal points to. `flip` reverses the winding.
void quad(WorldMesh& m, std::uint32_t a0, std::uint32_t a1, std::uint32_t b0, std::uint32_t b1, bool flip) {
  if (!flip) {
    m.indices.insert(m.indices.end(), {a0, a1, b0, b0, a1, b1});
  } else {
    m.indices.insert(m.indices.end(), {a0, b0, a1, b0, b1, a1});
  }
}

// Andrew's monotone chain convex hull (counter-clockwise), on inertial x–y; z rides along.
std::vector<glm::dvec3> convex_hull(std::vector<glm::dvec3> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const glm::dvec3& a, const glm::dvec3& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (pts.size() < 3) return pts;
  auto cross = [](const glm::dvec3& o, const glm::dvec3& a, const glm::dvec3& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<glm::dvec3> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Largest number of cross-sections per lane section: bounds the work on absurd input.
constexpr std::size_t kMaxSamples = 1u << 20;

}  // namespace

bool lane_tile_kind(LaneType type, TileKind& kind) {
  switch (type) {
    case LaneType::none:
      return false;
    case LaneType::driving:
    case LaneType::entry:
    case LaneType::exit:
    case LaneType::on_ramp:
    case LaneType::off_ramp:
    case LaneType::connecting_ramp:
    case LaneType::bidirectional:
      kind = TileKind::road;
      return true;
    default:
      kind = TileKind::shoulder;
      return true;
  }
}

std::vector<double> surface_samples(const Road& r, double s0, double s1, const SurfaceOptions& o) {
  std::vector<double> out;
  s1 = std::min(s1, r.length);
  out.push_back(s0);
  if (!(s1 > s0)) return out;
  const double tol = std::max(o.max_chord_error, 1e-4);
  const double max_step = std::max(o.max_step, 0.05);
  const double min_step = std::max(0.05, (s1 - s0) / static_cast<double>(kMaxSamples));
  double s = s0;
  while (s < s1 - 1e-9) {
    double step = max_step;
    const RefPoint p = reference_at(r, s);
    double t_min = 0, t_max = 0;
    road_extent(r, s, t_min, t_max);
    const double k = std::abs(p.curvature);
    if (k > 1e-12) {
      const double t_in = p.curvature > 0 ? t_max : -t_min;  // the edge on the inside of the curve
      const double k_edge = k / std::max(0.05, 1.0 - k * std::max(0.0, t_in));
      step = std::min(step, std::sqrt(8.0 * tol / k_edge));
    }
    if (const Cubic* e = r.elevation.at(s)) {
      const double zpp = std::abs(2 * e->c + 6 * e->d * (s - e->s0)) + std::abs(6 * e->d) * max_step;
      if (zpp > 1e-12) step = std::min(step, std::sqrt(8.0 * tol / zpp));
    }
    step = std::max(step, min_step);
    double next = std::min(s + step, s1);
    // Stop at the next geometry or elevation boundary, where curvature or z'' may jump.
    for (const Geometry& g : r.geometry) {
      if (g.s > s + 1e-9 && g.s < next) next = g.s;
    }
    for (const Cubic& c : r.elevation.pieces) {
      if (c.s0 > s + 1e-9 && c.s0 < next) next = c.s0;
    }
    out.push_back(next);
    s = next;
  }
  return out;
}

float mark_atlas_u(MarkType inner, MarkType outer, float u) {
  const int column = static_cast<int>(inner) * 3 + static_cast<int>(outer);
  return (static_cast<float>(column) + kMarkMargin +
          std::clamp(u, 0.0f, 1.0f) * (1.0f - 2.0f * kMarkMargin)) /
         static_cast<float>(kMarkColumns);
}

namespace {
MarkType mark_at(const std::vector<RoadMark>& marks, double s) {
  MarkType t = MarkType::none;
  for (const RoadMark& m : marks) {
    if (m.s0 > s + 1e-9) break;
    t = m.type;
  }
  return t;
}
// The lane one step further out on the same side, or null.
const Lane* outer_neighbour(const LaneSection& sec, const Lane& lane) {
  return sec.lane(lane.id > 0 ? lane.id + 1 : lane.id - 1);
}
}  // namespace

std::vector<std::uint8_t> lane_marking_texture(int column_width, int height) {
  const int w = column_width * kMarkColumns;
  std::vector<std::uint8_t> px;
  px.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(height) * 4);
  constexpr double kLine = 0.12 / 3.5;  // a 12 cm line across a 3.5 m lane
  auto painted = [](MarkType t, double v) {
    return t == MarkType::solid || (t == MarkType::broken && v < 1.0 / 3.0);  // broken: 4 m in 12 m
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < w; ++x) {
      const int column = x / column_width;
      const auto inner = static_cast<MarkType>(column / 3), outer = static_cast<MarkType>(column % 3);
      const double cu = (x % column_width + 0.5) / column_width, v = (y + 0.5) / height;
      const double u = std::clamp((cu - kMarkMargin) / (1.0 - 2.0 * kMarkMargin), 0.0, 1.0);
      const bool line = (u > 1.0 - kLine && painted(outer, v)) || (u < 0.5 * kLine && painted(inner, v));
      const auto grey = static_cast<std::uint8_t>(60 + ((x * 7 + y * 13) % 5));
      const std::uint8_t c = line ? 232 : grey;
      px.insert(px.end(), {c, c, static_cast<std::uint8_t>(line ? 232 : grey + 3), 255});
    }
  }
  return px;
}

void lane_marks_at(const Road& road, const LaneSection& sec, const Lane& lane, double s, MarkType& inner,
                   MarkType& outer) {
  const bool inner_most = lane.id == 1 || lane.id == -1;
  if (road.has_marks) {
    outer = mark_at(lane.marks, s);
    inner = inner_most ? mark_at(sec.center.marks, s) : MarkType::none;
    return;
  }
  // The usual markings, for roads whose file has none.
  const bool driving = lane.type == LaneType::driving;
  const Lane* next = outer_neighbour(sec, lane);
  const bool next_driving = next && next->type == LaneType::driving;
  outer = !driving ? MarkType::none : next_driving ? MarkType::broken : MarkType::solid;
  inner = inner_most && driving ? MarkType::solid : MarkType::none;
}

RoadSurface build_road_surface(const RoadNetwork& net, const SurfaceOptions& o) {
  RoadSurface out;
  std::vector<std::vector<glm::dvec3>> floor_points(net.junctions.size());
  for (const Road& r : net.roads) {
    if (o.junction_floors && r.junction >= 0 && static_cast<std::size_t>(r.junction) < net.junctions.size()) {
      std::vector<glm::dvec3>& pts = floor_points[static_cast<std::size_t>(r.junction)];
      for (std::size_t si = 0; si < r.sections.size(); ++si) {
        const LaneSection& sec = r.sections[si];
        for (double s : surface_samples(r, sec.s0, sec.s1, o)) {
          const Section f = section_frame(r, s);
          double t_min = 0, t_max = 0;
          road_extent(r, s, t_min, t_max);
          pts.push_back(point_at(f, t_min));
          pts.push_back(point_at(f, t_max));
        }
      }
      continue;
    }
    for (std::size_t si = 0; si < r.sections.size(); ++si) {
      const LaneSection& sec = r.sections[si];
      std::vector<double> ss = surface_samples(r, sec.s0, sec.s1, o);
      if (ss.size() < 2) continue;
      // A cross-section wherever a marking changes, so the change falls on it.
      const std::size_t n_samples = ss.size();
      for (const Lane* l : {&sec.center}) {
        for (const RoadMark& mk : l->marks)
          if (mk.s0 > sec.s0 + 1e-6 && mk.s0 < sec.s1 - 1e-6) ss.push_back(mk.s0);
      }
      for (const std::vector<Lane>* side : {&sec.left, &sec.right})
        for (const Lane& l : *side)
          for (const RoadMark& mk : l.marks)
            if (mk.s0 > sec.s0 + 1e-6 && mk.s0 < sec.s1 - 1e-6) ss.push_back(mk.s0);
      if (ss.size() != n_samples) {
        std::sort(ss.begin(), ss.end());
        ss.erase(std::unique(ss.begin(), ss.end(), [](double a, double b) { return b - a < 1e-6; }),
                 ss.end());
      }
      std::vector<Section> frames;
      frames.reserve(ss.size());
      for (double s : ss) frames.push_back(section_frame(r, s));
      for (const std::vector<Lane>* side : {&sec.left, &sec.right}) {
        const bool left = side == &sec.left;
        for (const Lane& lane : *side) {
          TileKind kind;
          if (!lane_tile_kind(lane.type, kind)) continue;
          WorldMesh& m = kind == TileKind::road ? out.road : out.shoulder;
          std::vector<char> empty(ss.size());
          std::vector<glm::dvec3> in_pts(ss.size()), out_pts(ss.size());
          for (std::size_t i = 0; i < ss.size(); ++i) {
            double ti = 0, to = 0;
            lane_edges(r, si, lane.id, ss[i], ti, to);
            empty[i] = std::abs(to - ti) < 1e-4;
            in_pts[i] = point_at(frames[i], ti);
            out_pts[i] = point_at(frames[i], to);
          }
          // Runs of segments with the same marks share vertices; where the marks change (a <roadMark>
          // sOffset) the run ends and the next starts on the same cross-section in its own column.
          std::size_t i0 = 0;
          while (i0 + 1 < ss.size()) {
            MarkType mi{}, mo{};
            lane_marks_at(r, sec, lane, 0.5 * (ss[i0] + ss[i0 + 1]), mi, mo);
            std::size_t i1 = i0 + 1;
            for (; i1 + 1 < ss.size(); ++i1) {
              MarkType ni{}, no{};
              lane_marks_at(r, sec, lane, 0.5 * (ss[i1] + ss[i1 + 1]), ni, no);
              if (ni != mi || no != mo) break;
            }
            const float u0 = mark_atlas_u(mi, mo, 0.0f), u1 = mark_atlas_u(mi, mo, 1.0f);
            const auto base = static_cast<std::uint32_t>(m.positions.size());
            for (std::size_t i = i0; i <= i1; ++i) {
              const glm::vec3 n = engine_normal(normal_at(frames[i]));
              const float v = static_cast<float>(ss[i] / o.texture_period);
              m.add_vertex(to_engine(in_pts[i]), n, u0, v);
              m.add_vertex(to_engine(out_pts[i]), n, u1, v);
            }
            for (std::size_t i = i0; i < i1; ++i) {
              if (empty[i] && empty[i + 1]) continue;
              const auto a = base + static_cast<std::uint32_t>(2 * (i - i0));
              // Right lanes: outer edge to the right of travel in +s, so (inner_i, outer_i, inner_i+1) is
              // counter-clockwise seen from above; left lanes mirror it.
              quad(m, a, a + 1, a + 2, a + 3, left);
            }
            i0 = i1;
          }
        }
      }
      if (!o.guardrails || r.junction >= 0) continue;
      for (const std::vector<Lane>* side : {&sec.left, &sec.right}) {
        if (side->empty()) continue;
        const bool left = side == &sec.left;
        const double sign = left ? 1.0 : -1.0;
        const int outer_id = side->back().id;
        // Four faces (inner, top, outer, bottom), each a strip with its own normal for flat shading.
        for (int face = 0; face < 4; ++face) {
          WorldMesh& m = out.guardrail;
          const auto base = static_cast<std::uint32_t>(m.positions.size());
          for (std::size_t i = 0; i < ss.size(); ++i) {
            double ti = 0, to = 0;
            lane_edges(r, si, outer_id, ss[i], ti, to);
            const Section& f = frames[i];
            const double t_in = to + sign * o.guardrail_offset, t_out = t_in + sign * o.guardrail_thickness;
            const double z_edge = point_at(f, to).z;
            const glm::dvec3 pin = point_at(f, t_in), pout = point_at(f, t_out);
            const glm::dvec3 lo_in(pin.x, pin.y, z_edge + o.guardrail_bottom),
                hi_in(pin.x, pin.y, z_edge + o.guardrail_top);
            const glm::dvec3 lo_out(pout.x, pout.y, z_edge + o.guardrail_bottom),
                hi_out(pout.x, pout.y, z_edge + o.guardrail_top);
            const glm::dvec3 outward = sign * glm::dvec3(-std::sin(f.ref.hdg), std::cos(f.ref.hdg), 0.0);
            glm::dvec3 a, b, n;
            switch (face) {
              case 0:
                a = lo_in;
                b = hi_in;
                n = -outward;
                break;
              case 1:
                a = hi_in;
                b = hi_out;
                n = {0, 0, 1};
                break;
              case 2:
                a = hi_out;
                b = lo_out;
                n = outward;
                break;
              default:
                a = lo_out;
                b = lo_in;
                n = {0, 0, -1};
                break;
            }
            const float v = static_cast<float>(ss[i] / o.texture_period);
            m.add_vertex(to_engine(a), engine_normal(n), 0.0f, v);
            m.add_vertex(to_engine(b), engine_normal(n), 1.0f, v);
          }
          for (std::size_t i = 0; i + 1 < ss.size(); ++i) {
            const auto a = base + static_cast<std::uint32_t>(2 * i);
            quad(m, a, a + 1, a + 2, a + 3, left);
          }
        }
      }
    }
  }
  for (const std::vector<glm::dvec3>& pts : floor_points) {
    const std::vector<glm::dvec3> hull = convex_hull(pts);
    if (hull.size() < 3) continue;
    glm::dvec3 c(0.0);
    for (const glm::dvec3& p : hull) c += p;
    c /= static_cast<double>(hull.size());
    WorldMesh& m = out.junction;
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    m.add_vertex(to_engine(c), up, static_cast<float>(c.x / o.texture_period),
                 static_cast<float>(c.y / o.texture_period));
    for (const glm::dvec3& p : hull)
      m.add_vertex(to_engine(p), up, static_cast<float>(p.x / o.texture_period),
                   static_cast<float>(p.y / o.texture_period));
    const auto n = static_cast<std::uint32_t>(hull.size());
    for (std::uint32_t i = 0; i < n; ++i) {
      // The hull is counter-clockwise seen from +z, so (centre, p_i, p_i+1) faces up.
      m.indices.insert(m.indices.end(), {base, base + 1 + i, base + 1 + (i + 1) % n});
    }
  }
  return out;
}

}  // namespace cw::road
