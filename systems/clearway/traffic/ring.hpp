// A closed ring road as OpenDRIVE text, for the traffic benchmark and tests: two half-circle arcs of
// radius length/(2π), each the other's successor, with `lanes` right lanes (one driving direction,
// 3.5 m wide) linked lane to lane, so traffic circulates forever.
#pragma once

#include <string>

namespace cw::traffic {

std::string make_ring_xodr(double length, int lanes);

}  // namespace cw::traffic
