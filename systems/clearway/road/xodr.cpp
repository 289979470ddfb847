#include "clearway/road/xodr.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <pugixml.hpp>

#include "clearway/platform/user_files.hpp"
#include "clearway/road/query.hpp"

namespace cw::road {

namespace {

// Largest magnitude accepted for any number in the file: 1e9 m is far beyond any real road network, and
// the bound keeps every later computation finite.
constexpr double kMaxMagnitude = 1e9;
// Longest road or geometry accepted (m): 1000 km, which bounds the samples that meshing and projection take.
constexpr double kMaxLength = 1e6;
// Sharpest curvature accepted for an arc or spiral (1/m): a radius of 0.1 m, far tighter than any road.
constexpr double kMaxCurvature = 10.0;
// Most a single arc or spiral may turn (rad, about 160 full circles). Evaluating a spiral far from its
// curvature zero integrates its heading in panels of a quarter radian, so this bounds that work.
constexpr double kMaxTurn = 1000.0;

// Numbers in messages: "%g" for values as written, "%.6f" for coordinates, "%.3g" for small gaps.
std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string fmt_f6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}
std::string fmt_g3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  std::size_t line_of(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it =
        std::upper_bound(line_starts_.begin(), line_starts_.end(), static_cast<std::size_t>(offset));
    return static_cast<std::size_t>(it - line_starts_.begin());
  }

  // "<file>:<line>: <element>: <problem>"
  bool fail(const pugi::xml_node& node, const std::string& element, const std::string& problem) {
    error.clear();
    error.append(name_);
    const std::size_t line = node ? line_of(node.offset_debug()) : 0;
    if (line > 0) {
      error.append(":");
      error.append(std::to_string(line));
    }
    error.append(": ");
    error.append(element);
    error.append(": ");
    error.append(problem);
    return false;
  }

  // Reads attribute `attr` of `node` as a finite number within ±kMaxMagnitude. A missing optional
  // attribute leaves `out` unchanged.
  bool number(const pugi::xml_node& node, const char* attr, const std::string& element, double& out,
              bool required = true) {
    const pugi::xml_attribute a = node.attribute(attr);
    if (!a) {
      if (!required) return true;
      return fail(node, element, std::string("missing attribute '") + attr + "'");
    }
    const char* v = a.value();
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(v, &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (end == v || (end && *end) || !std::isfinite(d) || std::abs(d) > kMaxMagnitude) {
      std::string p = "attribute '";
      p.append(attr);
      p.append("' is not a finite number in range: '");
      p.append(v);
      p.append("'");
      return fail(node, element, p);
    }
    out = d;
    return true;
  }

  bool integer(const pugi::xml_node& node, const char* attr, const std::string& element, int& out) {
    double d = 0;
    if (!number(node, attr, element, d)) return false;
    if (d != std::floor(d) || std::abs(d) > 1e6) {
      return fail(node, element, std::string("attribute '") + attr + "' is not an integer lane id");
    }
    out = static_cast<int>(d);
    return true;
  }

  bool cubic(const pugi::xml_node& node, const char* s_attr, const std::string& element, Cubic& c,
             double s_base = 0.0) {
    double s = 0;
    if (!number(node, s_attr, element, s)) return false;
    c.s0 = s_base + s;
    return number(node, "a", element, c.a) && number(node, "b", element, c.b) &&
           number(node, "c", element, c.c) && number(node, "d", element, c.d);
  }

  // The `child` records of `parent` as a profile sorted by s: s from `s_attr` (road s, or a lane record's
  // sOffset from its section's start `s_base`).
  bool profile(const pugi::xml_node& parent, const char* child, const std::string& element, CubicProfile& out,
               const char* s_attr = "s", double s_base = 0.0) {
    for (pugi::xml_node n = parent.child(child); n; n = n.next_sibling(child)) {
      Cubic c;
      if (!cubic(n, s_attr, element, c, s_base)) return false;
      out.pieces.push_back(c);
    }
    std::stable_sort(out.pieces.begin(), out.pieces.end(),
                     [](const Cubic& a, const Cubic& b) { return a.s0 < b.s0; });
    return true;
  }

  bool contact(const pugi::xml_node& node, const std::string& element, Contact& out) {
    const std::string v = node.attribute("contactPoint").value();
    if (v == "start") {
      out = Contact::start;
    } else if (v == "end") {
      out = Contact::end;
    } else {
      return fail(node, element, "contactPoint must be 'start' or 'end', not '" + v + "'");
    }
    return true;
  }

  bool road_link(const pugi::xml_node& node, const std::string& element, RoadLink& out) {
    if (!node) return true;
    const std::string type = node.attribute("elementType").value();
    out.element_id = node.attribute("elementId").value();
    if (out.element_id.empty()) return fail(node, element, "missing attribute 'elementId'");
    if (type == "road") {
      out.type = LinkType::road;
      return contact(node, element, out.contact);
    }
    if (type == "junction") {
      out.type = LinkType::junction;
      return true;
    }
    return fail(node, element, "elementType must be 'road' or 'junction', not '" + type + "'");
  }

  bool geometry(const pugi::xml_node& node, const std::string& road_desc, std::size_t index, Geometry& g) {
    const std::string el = "<geometry> " + std::to_string(index) + " in " + road_desc;
    if (!number(node, "s", el, g.s) || !number(node, "x", el, g.x) || !number(node, "y", el, g.y) ||
        !number(node, "hdg", el, g.hdg) || !number(node, "length", el, g.length))
      return false;
    if (g.length < 0) return fail(node, el, "negative length " + fmt_g(g.length));
    if (g.length > kMaxLength) return fail(node, el, "length " + fmt_g(g.length) + " exceeds 1000 km");
    pugi::xml_node shape;
    for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling()) {
      if (c.type() != pugi::node_element) continue;
      const std::string n = c.name();
      if (n == "userData" || n == "include") continue;
      if (shape)
        return fail(c, el, "has more than one shape (<" + std::string(shape.name()) + "> and <" + n + ">)");
      shape = c;
    }
    if (!shape) return fail(node, el, "has no shape (line, arc, spiral, poly3 or paramPoly3)");
    const std::string kind = shape.name();
    const std::string sel = "<" + kind + "> of " + el;
    if (kind == "line") {
      g.kind = GeometryKind::line;
    } else if (kind == "arc") {
      g.kind = GeometryKind::arc;
      if (!number(shape, "curvature", sel, g.k0)) return false;
    } else if (kind == "spiral") {
      g.kind = GeometryKind::spiral;
      if (!number(shape, "curvStart", sel, g.k0) || !number(shape, "curvEnd", sel, g.k1)) return false;
    } else if (kind == "poly3") {
      g.kind = GeometryKind::poly3;
      if (!number(shape, "a", sel, g.c[0]) || !number(shape, "b", sel, g.c[1]) ||
          !number(shape, "c", sel, g.c[2]) || !number(shape, "d", sel, g.c[3]))
        return false;
    } else if (kind == "paramPoly3") {
      g.kind = GeometryKind::param_poly3;
      static const char* const names[8] = {"aU", "bU", "cU", "dU", "aV", "bV", "cV", "dV"};
      for (int i = 0; i < 8; ++i) {
        if (!number(shape, names[i], sel, g.c[i])) return false;
      }
      const pugi::xml_attribute pr = shape.attribute("pRange");
      const std::string range = pr ? pr.value() : "normalized";  // §7.7: the default is normalized
      if (range == "normalized") {
        g.normalized = true;
      } else if (range == "arcLength") {
        g.normalized = false;
      } else {
        return fail(shape, sel, "pRange must be 'arcLength' or 'normalized', not '" + range + "'");
      }
    } else {
      return fail(shape, el, "unknown geometry type <" + kind + ">");
    }
    if (g.kind == GeometryKind::arc || g.kind == GeometryKind::spiral) {
      for (const double k : {g.k0, g.k1}) {
        if (std::abs(k) > kMaxCurvature)
          return fail(shape, sel,
                      "curvature " + fmt_g(k) + " 1/m is beyond ±10 1/m (a radius under 0.1 m)");
      }
      // A spiral's curvature is linear in s, so its turn is the integral of |k0 + (k1 − k0)s/L|.
      const double a = std::abs(g.k0), b = std::abs(g.k1);
      const double turn = g.kind == GeometryKind::arc || (g.k0 >= 0) == (g.k1 >= 0)
                              ? 0.5 * (a + (g.kind == GeometryKind::arc ? a : b)) * g.length
                              : 0.5 * (a * a + b * b) / (a + b) * g.length;
      if (turn > kMaxTurn)
        return fail(shape, sel,
                    "turns " + fmt_g(turn) + " rad over its " + fmt_g(g.length) +
                        " m; at most 1000 rad (about 160 circles) is accepted");
    }
    g.prepare();
    return true;
  }

  bool lane(const pugi::xml_node& node, const std::string& sec_desc, double sec_s0, Lane& l) {
    const std::string el0 = "<lane> in " + sec_desc;
    if (!integer(node, "id", el0, l.id)) return false;
    const std::string el = "<lane> " + std::to_string(l.id) + " in " + sec_desc;
    l.type = lane_type_from_string(node.attribute("type").value());
    if (!profile(node, "width", "<width> of " + el, l.width, "sOffset", sec_s0) ||
        !profile(node, "border", "<border> of " + el, l.border, "sOffset", sec_s0))
      return false;
    if (l.id == 0) l.border.pieces.clear();  // the centre lane has no extent
    for (pugi::xml_node m = node.child("roadMark"); m; m = m.next_sibling("roadMark")) {
      RoadMark mark;
      double offset = 0.0;
      if (m.attribute("sOffset") && !number(m, "sOffset", "<roadMark> of " + el, offset)) return false;
      mark.s0 = sec_s0 + offset;
      mark.type = mark_type_from_string(m.attribute("type").value());
      l.marks.push_back(mark);
    }
    std::stable_sort(l.marks.begin(), l.marks.end(),
                     [](const RoadMark& a, const RoadMark& b) { return a.s0 < b.s0; });
    if (const pugi::xml_node link = node.child("link")) {
      for (pugi::xml_node p = link.child("predecessor"); p; p = p.next_sibling("predecessor")) {
        int id = 0;
        if (!integer(p, "id", "<predecessor> of " + el, id)) return false;
        l.predecessors.push_back(id);
      }
      for (pugi::xml_node p = link.child("successor"); p; p = p.next_sibling("successor")) {
        int id = 0;
        if (!integer(p, "id", "<successor> of " + el, id)) return false;
        l.successors.push_back(id);
      }
    }
    return true;
  }

  bool side(const pugi::xml_node& node, const std::string& sec_desc, double sec_s0, int sign,
            std::vector<Lane>& out) {
    for (pugi::xml_node n = node.child("lane"); n; n = n.next_sibling("lane")) {
      Lane l;
      if (!lane(n, sec_desc, sec_s0, l)) return false;
      if (l.id * sign <= 0) {
        return fail(
            n, "<lane> " + std::to_string(l.id) + " in " + sec_desc,
            sign > 0 ? "lanes in <left> must have positive ids" : "lanes in <right> must have negative ids");
      }
      for (const Lane& o : out) {
        if (o.id == l.id)
          return fail(n, "<lane> " + std::to_string(l.id) + " in " + sec_desc, "duplicate lane id");
      }
      out.push_back(std::move(l));
    }
    std::sort(out.begin(), out.end(),
              [](const Lane& a, const Lane& b) { return std::abs(a.id) < std::abs(b.id); });
    return true;
  }

  // Lane borders (OpenDRIVE 1.6 §9.5.2): a lane's outer edge as t(ds) = a + b·ds + c·ds² + d·ds³ measured
  // from the centre lane (so the lane offset applies to it as to widths), instead of a width. Width and
  // border are exclusive in a lane group, and a file with both must be read by its widths. A lane with
  // borders and no widths gets width pieces: the difference between its border and the inner
  // neighbour's (0 for lanes ±1), expanded about every s where either of them starts a record, signed so
  // that width is positive on both sides (left: outer − inner, right: inner − outer).
  bool borders_to_widths(const pugi::xml_node& sec_node, const std::string& desc, double sec_s0, int sign,
                         std::vector<Lane>& lanes) {
    const CubicProfile* inner = nullptr;  // the previous lane's border; null: the centre lane, t = 0
    bool widths_inside = false;           // a lane nearer the centre is measured by widths
    for (Lane& l : lanes) {
      if (!l.border.pieces.empty() && l.width.pieces.empty() && widths_inside)
        return fail(sec_node, "<lane> " + std::to_string(l.id) + " in " + desc,
                    "a lane measured by <border> outside a lane measured by <width>: mixing the two on one "
                    "side is not supported");
      if (!l.width.pieces.empty() || l.border.pieces.empty()) {
        widths_inside = widths_inside || !l.width.pieces.empty();
        // Widths win where a lane has both; outside a border lane the inner edge would be unknown.
        if (inner)
          return fail(sec_node, "<lane> " + std::to_string(l.id) + " in " + desc,
                      "a lane measured by <width> outside a lane measured by <border>: mixing the two on one "
                      "side is not supported");
        continue;
      }
      std::vector<double> starts{sec_s0};
      for (const Cubic& c : l.border.pieces) starts.push_back(c.s0);
      if (inner)
        for (const Cubic& c : inner->pieces) starts.push_back(c.s0);
      std::sort(starts.begin(), starts.end());
      starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
      for (const double s1 : starts) {
        if (s1 < sec_s0) continue;
        const Cubic outer = expand_about(l.border, s1);
        const Cubic in = inner ? expand_about(*inner, s1) : Cubic{s1, 0, 0, 0, 0};
        const double k = sign > 0 ? 1.0 : -1.0;
        l.width.pieces.push_back(Cubic{s1, k * (outer.a - in.a), k * (outer.b - in.b), k * (outer.c - in.c),
                                       k * (outer.d - in.d)});
      }
      inner = &l.border;
    }
    return true;
  }

  // The piece of `p` that applies at s1, rewritten about s1: p(s1 + h) = a' + b'h + c'h² + d'h³.
  static Cubic expand_about(const CubicProfile& p, double s1) {
    const Cubic* c = p.at(s1);
    if (!c) return Cubic{s1, 0, 0, 0, 0};
    const double h = s1 - c->s0;
    return Cubic{s1, c->eval(s1), c->slope(s1), c->c + 3.0 * c->d * h, c->d};
  }

  bool lanes(const pugi::xml_node& road_node, const std::string& road_desc, Road& r) {
    const pugi::xml_node lanes_node = road_node.child("lanes");
    if (!lanes_node) return fail(road_node, road_desc, "missing lanes: no <lanes> element");
    if (!profile(lanes_node, "laneOffset", "<laneOffset> in " + road_desc, r.lane_offset)) return false;
    std::size_t index = 0;
    for (pugi::xml_node n = lanes_node.child("laneSection"); n; n = n.next_sibling("laneSection"), ++index) {
      const std::string desc = "<laneSection> " + std::to_string(index) + " in " + road_desc;
      LaneSection sec;
      if (!number(n, "s", desc, sec.s0)) return false;
      if (sec.s0 < -kContinuityTolerance || sec.s0 > r.length + kContinuityTolerance)
        return fail(n, desc,
                    "s " + fmt_g(sec.s0) + " lies outside the road (length " + fmt_g(r.length) + ")");
      if (!r.sections.empty() && sec.s0 < r.sections.back().s0)
        return fail(n, desc, "lane sections must be in increasing s");
      const pugi::xml_node center = n.child("center");
      if (!center || !center.child("lane"))
        return fail(center ? center : n, desc, "missing lanes: no center lane");
      if (!lane(center.child("lane"), desc, sec.s0, sec.center)) return false;
      if (sec.center.id != 0) return fail(center.child("lane"), desc, "the center lane must have id 0");
      if (const pugi::xml_node left = n.child("left")) {
        if (!side(left, desc, sec.s0, 1, sec.left)) return false;
      }
      if (const pugi::xml_node right = n.child("right")) {
        if (!side(right, desc, sec.s0, -1, sec.right)) return false;
      }
      if (!borders_to_widths(n, desc, sec.s0, 1, sec.left) ||
          !borders_to_widths(n, desc, sec.s0, -1, sec.right))
        return false;
      r.has_marks = r.has_marks || !sec.center.marks.empty();
      for (const std::vector<Lane>* side : {&sec.left, &sec.right})
        for (const Lane& l : *side) r.has_marks = r.has_marks || !l.marks.empty();
      r.sections.push_back(std::move(sec));
    }
    if (r.sections.empty()) return fail(lanes_node, road_desc, "missing lanes: no <laneSection>");
    for (std::size_t i = 0; i < r.sections.size(); ++i) {
      r.sections[i].s1 = i + 1 < r.sections.size() ? r.sections[i + 1].s0 : r.length;
    }
    return true;
  }

  bool road(const pugi::xml_node& node, Road& r) {
    r.id = node.attribute("id").value();
    r.name = node.attribute("name").value();
    const std::string desc = "<road> '" + r.id + "'";
    if (!node.attribute("id")) return fail(node, desc, "missing attribute 'id'");
    if (!number(node, "length", desc, r.length)) return false;
    if (r.length < 0) return fail(node, desc, "negative length " + fmt_g(r.length));
    if (r.length > kMaxLength) return fail(node, desc, "length " + fmt_g(r.length) + " exceeds 1000 km");
    r.junction_id = node.attribute("junction") ? node.attribute("junction").value() : "-1";
    if (const pugi::xml_node link = node.child("link")) {
      if (!road_link(link.child("predecessor"), "<predecessor> of " + desc, r.predecessor)) return false;
      if (!road_link(link.child("successor"), "<successor> of " + desc, r.successor)) return false;
    }
    const pugi::xml_node plan = node.child("planView");
    if (!plan) return fail(node, desc, "missing <planView>");
    std::size_t index = 0;
    for (pugi::xml_node g = plan.child("geometry"); g; g = g.next_sibling("geometry"), ++index) {
      Geometry geo;
      if (!geometry(g, desc, index, geo)) return false;
      if (!r.geometry.empty()) {
        const Geometry& prev = r.geometry.back();
        const std::string el = "<geometry> " + std::to_string(index) + " in " + desc;
        const double prev_end_s = prev.s + prev.length;
        if (!(std::abs(geo.s - prev_end_s) <= kContinuityTolerance)) {
          return fail(g, el,
                      "discontinuous reference line: starts at s=" + fmt_f6(geo.s) +
                          " but the previous geometry ends at s=" + fmt_f6(prev_end_s));
        }
        const RefPoint e = prev.eval(prev.length);
        const double gap = std::hypot(e.x - geo.x, e.y - geo.y);
        const double dh = std::remainder(e.hdg - geo.hdg, 2.0 * std::numbers::pi);
        if (!(gap <= kContinuityTolerance) || !(std::abs(dh) <= kContinuityTolerance)) {
          std::string p = "discontinuous reference line: the previous geometry ends at (";
          p.append(fmt_f6(e.x)).append(", ").append(fmt_f6(e.y)).append(") heading ");
          p.append(fmt_f6(e.hdg)).append(" but this one starts at (").append(fmt_f6(geo.x)).append(", ");
          p.append(fmt_f6(geo.y)).append(") heading ").append(fmt_f6(geo.hdg));
          p.append(" (gap ").append(fmt_g3(gap)).append(" m, ").append(fmt_g3(std::abs(dh))).append(" rad)");
          return fail(g, el, p);
        }
      }
      r.geometry.push_back(std::move(geo));
    }
    if (r.geometry.empty()) return fail(plan, desc, "the <planView> has no <geometry>");
    const double sum = r.geometry_length();
    const double start = r.geometry.front().s;
    if (!(std::abs(start) <= kContinuityTolerance))
      return fail(plan, desc, "the first geometry starts at s=" + fmt_g(start) + ", not 0");
    if (!(std::abs(sum - r.length) <= kContinuityTolerance)) {
      return fail(
          node, desc,
          "length " + fmt_f6(r.length) + " differs from the sum of its geometry lengths " + fmt_f6(sum));
    }
    if (const pugi::xml_node elev = node.child("elevationProfile")) {
      if (!profile(elev, "elevation", "<elevation> in " + desc, r.elevation)) return false;
    }
    if (const pugi::xml_node lat = node.child("lateralProfile")) {
      if (!profile(lat, "superelevation", "<superelevation> in " + desc, r.superelevation)) return false;
    }
    return lanes(node, desc, r);
  }

  bool junction(const pugi::xml_node& node, Junction& j) {
    j.id = node.attribute("id").value();
    j.name = node.attribute("name").value();
    const std::string desc = "<junction> '" + j.id + "'";
    if (!node.attribute("id")) return fail(node, desc, "missing attribute 'id'");
    // A direct junction (OpenDRIVE 1.7 §10.8) joins roads end to end with no connecting roads: each
    // connection names the road it leads into as linkedRoad, and contactPoint is that road's end.
    j.direct = std::string(node.attribute("type").value()) == "direct";
    for (pugi::xml_node c = node.child("connection"); c; c = c.next_sibling("connection")) {
      Connection con;
      con.id = c.attribute("id").value();
      const std::string cdesc = "<connection> '" + con.id + "' in " + desc;
      const std::string in = c.attribute("incomingRoad").value();
      const char* via_attr = j.direct || (!c.attribute("connectingRoad") && c.attribute("linkedRoad"))
                                 ? "linkedRoad"
                                 : "connectingRoad";
      const std::string via = c.attribute(via_attr).value();
      con.incoming_road = net_.road_index(in);
      con.connecting_road = net_.road_index(via);
      if (con.incoming_road < 0) return fail(c, cdesc, "incomingRoad '" + in + "' does not exist");
      if (con.connecting_road < 0)
        return fail(c, cdesc, std::string(via_attr) + " '" + via + "' does not exist");
      if (!contact(c, cdesc, con.contact)) return false;
      for (pugi::xml_node ll = c.child("laneLink"); ll; ll = ll.next_sibling("laneLink")) {
        LaneLink link;
        if (!integer(ll, "from", "<laneLink> of " + cdesc, link.from) ||
            !integer(ll, "to", "<laneLink> of " + cdesc, link.to))
          return false;
        con.lane_links.push_back(link);
      }
      j.connections.push_back(std::move(con));
    }
    return true;
  }

  bool resolve(const pugi::xml_node& root) {
    std::size_t i = 0;
    for (pugi::xml_node n = root.child("road"); n; n = n.next_sibling("road"), ++i) {
      Road& r = net_.roads[i];
      const std::string desc = "<road> '" + r.id + "'";
      for (RoadLink* l : {&r.predecessor, &r.successor}) {
        if (l->type == LinkType::road) {
          l->index = net_.road_index(l->element_id);
          if (l->index < 0)
            return fail(n, desc, "links to road '" + l->element_id + "', which does not exist");
        } else if (l->type == LinkType::junction) {
          l->index = junction_index(l->element_id);
          if (l->index < 0)
            return fail(n, desc, "links to junction '" + l->element_id + "', which does not exist");
        }
      }
      if (r.junction_id != "-1" && !r.junction_id.empty()) {
        r.junction = junction_index(r.junction_id);
        if (r.junction < 0)
          return fail(n, desc, "belongs to junction '" + r.junction_id + "', which does not exist");
      }
    }
    return true;
  }

  int junction_index(const std::string& id) const {
    for (std::size_t k = 0; k < net_.junctions.size(); ++k) {
      if (net_.junctions[k].id == id) return static_cast<int>(k);
    }
    return -1;
  }

  bool run(RoadNetwork& out) {
    pugi::xml_document doc;
    const pugi::xml_parse_result res =
        doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_auto);
    if (!res) {
      error = name_ + ":" + std::to_string(line_of(res.offset)) +
              ": <OpenDRIVE>: malformed XML: " + res.description();
      return false;
    }
    const pugi::xml_node root = doc.child("OpenDRIVE");
    if (!root) return fail(doc.first_child(), "document", "the root element is not <OpenDRIVE>");
    net_.source = name_;
    for (pugi::xml_node n = root.child("road"); n; n = n.next_sibling("road")) {
      Road r;
      if (!road(n, r)) return false;
      for (const Road& o : net_.roads) {
        if (o.id == r.id) return fail(n, "<road> '" + r.id + "'", "duplicate road id");
      }
      net_.roads.push_back(std::move(r));
    }
    if (net_.roads.empty()) return fail(root, "<OpenDRIVE>", "has no <road>");
    for (pugi::xml_node n = root.child("junction"); n; n = n.next_sibling("junction")) {
      Junction j;
      if (!junction(n, j)) return false;
      net_.junctions.push_back(std::move(j));
    }
    if (!resolve(root)) return false;
    out = std::move(net_);
    return true;
  }

  std::string error;

 private:
  std::string_view text_;
  std::string name_;
  std::vector<std::size_t> line_starts_;
  RoadNetwork net_;
};

}  // namespace

Status parse_xodr(std::string_view text, const std::string& name, RoadNetwork& out) {
  out = RoadNetwork{};
  Parser p(text, name);
  if (!p.run(out)) {
    out = RoadNetwork{};
    return Status(Errc::bad_format, std::move(p.error));
  }
  return Status::ok();
}

Status load_xodr(const std::string& path, RoadNetwork& out) {
  out = RoadNetwork{};
  std::string text;
  if (read_text_file(path, text) != FileRead::ok) {
    return Status(Errc::bad_file, path + ": cannot open the file");
  }
  return parse_xodr(text, path, out);
}

}  // namespace cw::road
