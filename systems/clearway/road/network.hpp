// The road network of an OpenDRIVE file (ASAM OpenDRIVE 1.6), as plain structs.
//
// Frames. OpenDRIVE's inertial frame is x east, y north, z up (m); the road's reference-line frame is
// (s, t, h): s along the reference line, t to its left, h up (§2.3, §7.2). Engine meshes are +y up
// (glTF); `to_engine` maps inertial (x, y, z) to engine (x, z, −y), which keeps the frame right-handed.
//
// Lanes (§9): a road is split along s into lane sections. In each, lane 0 is the centre lane (no width)
// on the lane offset curve; left lanes have ids 1, 2, … (t > 0) and right lanes −1, −2, … (t < 0). Each
// lane's width is a cubic in ds from its record's sOffset, measured from the section start. In right-hand
// traffic (the OpenDRIVE default), right lanes run with increasing s and left lanes against it.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "clearway/road/geometry.hpp"

namespace cw::road {

// a + b·ds + c·ds² + d·ds³ with ds = s − s0 (§2.5 polynomials).
struct Cubic {
  double s0 = 0, a = 0, b = 0, c = 0, d = 0;
  double eval(double s) const {
    const double ds = s - s0;
    return a + ds * (b + ds * (c + ds * d));
  }
  double slope(double s) const {
    const double ds = s - s0;
    return b + ds * (2 * c + ds * 3 * d);
  }
};

// Piecewise cubic over s: the record with the greatest s0 ≤ s applies, before the first record the first
// one (extrapolated); an empty profile is 0 (§8.2, §8.4).
struct CubicProfile {
  std::vector<Cubic> pieces;  // sorted by s0
  const Cubic* at(double s) const;
  // With no record or one (most profiles), without the search.
  double eval(double s) const {
    if (pieces.size() <= 1) return pieces.empty() ? 0.0 : pieces.front().eval(s);
    return at(s)->eval(s);
  }
  double slope(double s) const {
    if (pieces.size() <= 1) return pieces.empty() ? 0.0 : pieces.front().slope(s);
    return at(s)->slope(s);
  }
};

enum class LaneType : std::uint8_t {
  none,
  driving,
  shoulder,
  border,
  stop,
  restricted,
  parking,
  median,
  sidewalk,
  biking,
  curb,
  entry,
  exit,
  on_ramp,
  off_ramp,
  connecting_ramp,
  bidirectional,
  other,
};
const char* to_string(LaneType type);
LaneType lane_type_from_string(const std::string& name);  // unknown names give LaneType::other

// A lane's marking line (<roadMark>, OpenDRIVE 1.6 §9.6), on its outer edge (the centre lane's: on t = 0
// between the two sides), simplified to what the road texture draws: "solid solid", "solid broken" and
// "broken solid" draw solid, "botts dots" broken, "grass", "curb" and "edge" nothing.
enum class MarkType : std::uint8_t { none, solid, broken };
struct RoadMark {
  double s0 = 0;  // section start + sOffset
  MarkType type = MarkType::none;
};
MarkType mark_type_from_string(const std::string& name);

struct Lane {
  int id = 0;
  std::vector<RoadMark> marks;  // sorted by s0; empty: no <roadMark> (see Road::has_marks)
  LaneType type = LaneType::none;
  CubicProfile width;  // s0 = section start + sOffset
  // <border> records as read (t of the lane's outer edge, s0 as for width). When a lane has borders and
  // no widths, the reader turns them into `width` (differences of neighbouring borders), so every query
  // uses widths.
  CubicProfile border;
  // <link>: the lanes of the neighbouring section or road this lane continues into (§9.4).
  std::vector<int> predecessors, successors;
};

struct LaneSection {
  double s0 = 0, s1 = 0;    // [s0, s1) on the road
  std::vector<Lane> left;   // ids 1, 2, … in order, outwards
  std::vector<Lane> right;  // ids −1, −2, … in order, outwards
  Lane center;              // id 0
  const Lane* lane(int id) const;
  int lane_count() const { return static_cast<int>(left.size() + right.size()); }
};

enum class LinkType : std::uint8_t { none, road, junction };
enum class Contact : std::uint8_t { start, end };

struct RoadLink {
  LinkType type = LinkType::none;
  std::string element_id;
  int index = -1;  // into RoadNetwork::roads or ::junctions
  Contact contact = Contact::start;
};

struct Road {
  std::string id, name;
  double length = 0;        // the file's `length` attribute (m)
  std::string junction_id;  // "-1" for none
  int junction = -1;        // index into RoadNetwork::junctions
  RoadLink predecessor, successor;
  std::vector<Geometry> geometry;  // sorted by s
  CubicProfile elevation;          // z(s) (m), §8.2
  CubicProfile superelevation;     // roll(s) (rad), positive falls to the right, §8.4.1
  CubicProfile lane_offset;        // t of the centre lane (m), §9.3
  bool has_marks = false;          // some lane of the road has a <roadMark>
  std::vector<LaneSection> sections;

  double geometry_length() const;  // sum of the geometries' lengths
};

struct LaneLink {
  int from = 0, to = 0;
};

struct Connection {
  std::string id;
  // In a direct junction connecting_road is the linkedRoad: the road the incoming road runs straight into.
  int incoming_road = -1, connecting_road = -1;
  Contact contact = Contact::start;  // the end of the connecting road that meets the incoming road
  std::vector<LaneLink> lane_links;
};

struct Junction {
  std::string id, name;
  bool direct = false;  // type="direct" (OpenDRIVE 1.7): roads meet end to end, no connecting roads
  std::vector<Connection> connections;
};

struct RoadNetwork {
  std::string source;  // the file it came from
  std::vector<Road> roads;
  std::vector<Junction> junctions;
  int road_index(const std::string& id) const;  // −1 when absent
};

inline glm::dvec3 to_engine(const glm::dvec3& inertial) {
  return {inertial.x, inertial.z, -inertial.y};
}
inline glm::dvec3 from_engine(const glm::dvec3& engine) {
  return {engine.x, -engine.z, engine.y};
}

}  // namespace cw::road
