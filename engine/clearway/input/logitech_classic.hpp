// The classic Logitech force-feedback protocol (G29 native, G27, G25, Driving Force GT).
//
// Source: Linux drivers/hid/hid-lg4ff.c and berarma/new-lg4ff (command bytes), the wheels' report
// descriptors as dumped by Kethen/lg4ff_userspace (input layout), DESIGN.md §9.
//
// Output: 7-byte commands. The reports are unnumbered, so hidapi wants a report id 0x00 in front: every
// builder here returns the 8 bytes to hand to hid_write, [0] = 0x00.
//   autocentre off   f5 00 00 00 00 00 00
//   range            f8 81 lo hi 00 00 00        degrees, 40..900, little-endian
//   constant force   11 08 xx 80 00 00 00        slot 1; xx = 0x80 no force
//   native mode      f8 0a 00 00 00 00 00, then f8 09 mm 01 ss 00 00   (G29 mm=05 ss=01, G27 04/00,
//                    DFGT 03/00); the G25 uses the single f8 10 00 00 00 00 00
//
// Force sign convention: `fraction` > 0 is a clockwise torque, turning the rim to the right as the driver
// sees it, the same sign as DriverInput::steer. lg4ff maps a Linux FF level L to xx = (L + 0x8000) >> 8,
// so xx > 0x80 is the positive Linux direction; ForceFeedbackSettings::invert flips it where a wheel's
// firmware disagrees. The scale is symmetric: xx = 0x80 + round(127 * fraction), so -1 → 0x01, +1 → 0xff.
//
// Input reports (bytes as hidapi returns them; pedals read 0xff released, 0x00 floored):
//   G29   12 bytes: hat = b0 & 0x0f, buttons from bit 4 (25), wheel = u16 LE b4..b5 (centre 0x8000),
//         throttle b6, brake b7, clutch b8
//   G27   11 bytes: hat = b0 & 0x0f, buttons from bit 4 (22), wheel 14-bit = b4 << 6 | b3 >> 2 (centre
//   G25         8192), throttle b5, brake b6, clutch b7 (the G25 has 19 buttons, same layout)
//   DFGT   8 bytes: hat = b0 & 0x0f, buttons from bit 4 (21), wheel 14-bit = b4 | (b5 & 0x3f) << 8,
//         throttle b6, brake b7, no clutch
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "clearway/input/wheel_model.hpp"

namespace cw::input {

using LogitechReport = std::array<std::uint8_t, 8>;  // [0] = report id 0x00, then the 7 command bytes

inline constexpr int kLogitechMaxRangeDeg = 900;

LogitechReport logitech_autocentre_off();
LogitechReport logitech_set_range(int degrees);  // clamped to 40..900
// fraction of full force, -1..1 (clamped; NaN is no force)
LogitechReport logitech_constant_force(float fraction);
std::uint8_t logitech_force_byte(float fraction);
// The commands that move a wheel in compatibility mode (DF-EX) to its native mode; it then re-enumerates.
std::vector<LogitechReport> logitech_native_mode_switch(WheelModel target);

bool parse_logitech_report(WheelModel model, std::span<const std::uint8_t> report, WheelState& out);

}  // namespace cw::input
