// Small OpenDRIVE documents written inline by the road tests.
#pragma once

#include <cstdio>
#include <string>

namespace cw::road::test {

// "<geometry s x y hdg length>shape</geometry>"
inline std::string geometry_xml(double s, double x, double y, double hdg, double length,
                                const std::string& shape) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<geometry s=\"%.17g\" x=\"%.17g\" y=\"%.17g\" hdg=\"%.17g\" length=\"%.17g\">", s, x, y, hdg,
                length);
  std::string out = buf;
  out.append(shape).append("</geometry>\n");
  return out;
}

// One lane section: a driving lane of `width` m on each side.
inline std::string lanes_xml(double width = 3.5) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<lanes><laneSection s=\"0\">"
                "<left><lane id=\"1\" type=\"driving\"><width sOffset=\"0\" a=\"%.17g\" b=\"0\" c=\"0\" "
                "d=\"0\"/></lane></left>"
                "<center><lane id=\"0\" type=\"none\"/></center>"
                "<right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"%.17g\" b=\"0\" c=\"0\" "
                "d=\"0\"/></lane></right>"
                "</laneSection></lanes>\n",
                width, width);
  return buf;
}

// A one-road document; `extra` goes inside <road> after the planView (profiles).
inline std::string road_xml(double length, const std::string& geometries, const std::string& extra = "",
                            const std::string& lanes = lanes_xml()) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "<road name=\"r\" id=\"1\" junction=\"-1\" length=\"%.17g\">\n", length);
  std::string out = "<?xml version=\"1.0\"?>\n<OpenDRIVE>\n<header revMajor=\"1\" revMinor=\"6\"/>\n";
  out.append(buf)
      .append("<planView>\n")
      .append(geometries)
      .append("</planView>\n")
      .append(extra)
      .append(lanes);
  out.append("</road>\n</OpenDRIVE>\n");
  return out;
}

}  // namespace cw::road::test
