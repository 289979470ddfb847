#include "clearway/traffic/ring.hpp"

#include <cstdio>
#include <numbers>

namespace cw::traffic {

std::string make_ring_xodr(double length, int lanes) {
  const double radius = length / (2.0 * std::numbers::pi);
  const double half = 0.5 * length;
  std::string lane_xml;
  for (int i = 1; i <= lanes; ++i) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "<lane id=\"-%d\" type=\"driving\"><link><predecessor id=\"-%d\"/><successor id=\"-%d\"/>"
                  "</link><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>\n",
                  i, i, i);
    lane_xml.append(buf);
  }
  std::string out =
      "<?xml version=\"1.0\"?>\n<OpenDRIVE>\n<header revMajor=\"1\" revMinor=\"6\" name=\"ring\"/>\n";
  for (int r = 0; r < 2; ++r) {
    const int id = r + 1, other = 2 - r;
    char buf[1024];
    // Road 1 starts at the origin heading east and turns left; road 2 comes back from (0, 2R).
    std::snprintf(buf, sizeof buf,
                  "<road name=\"ring%d\" id=\"%d\" junction=\"-1\" length=\"%.17g\">\n"
                  "<link><predecessor elementType=\"road\" elementId=\"%d\" contactPoint=\"end\"/>"
                  "<successor elementType=\"road\" elementId=\"%d\" contactPoint=\"start\"/></link>\n"
                  "<planView><geometry s=\"0\" x=\"0\" y=\"%.17g\" hdg=\"%.17g\" length=\"%.17g\">"
                  "<arc curvature=\"%.17g\"/></geometry></planView>\n"
                  "<lanes><laneSection s=\"0\"><center><lane id=\"0\" type=\"none\"/></center><right>\n",
                  id, id, half, other, other, r == 0 ? 0.0 : 2.0 * radius, r == 0 ? 0.0 : std::numbers::pi,
                  half, 1.0 / radius);
    out.append(buf).append(lane_xml).append("</right></laneSection></lanes>\n</road>\n");
  }
  out.append("</OpenDRIVE>\n");
  return out;
}

}  // namespace cw::traffic
