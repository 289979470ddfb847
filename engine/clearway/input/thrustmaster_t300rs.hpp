// The Thrustmaster T300RS force-feedback protocol (PS3 normal and advanced modes).
//
// Source: Kimplul/hid-tmff2 (src/tmt300rs/hid-tmt300rs.c and docs/FFBEffects-T300RS.md), DESIGN.md §9.
// Output reports are numbered: report id 0x60 then 63 bytes, 64 in all, little-endian; hidapi takes the id
// as the first byte, so every builder returns the 64 bytes to hand to hid_write.
//   open              60 01 05
//   gain              60 02 gg                      0x00..0xff
//   autocentre        60 08 04 01 00, then 60 08 03 lo hi     strength 0..0xffff; 0 = off
//   range             60 08 11 lo hi                degrees × 0x3c, degrees clamped to 40..1080
//   upload constant   60 00 01 6a lo hi  <8 envelope bytes = 0>  00  4f ff ff 00 00 00 00 00 ff ff
//                     effect slot 1 (the driver sends id + 1), infinite duration (0xffff), no delay
//   play              60 00 01 89 41 00 00          count 0 = play until stopped
//   modify constant   60 00 01 0a lo hi             the running effect's new strength
//   stop              60 00 01 89 00
// Strength: signed 16-bit, the Windows driver's range [-16385, 16381]; level = round(16381 × fraction).
// Sign convention as in logitech_classic.hpp: fraction > 0 turns the rim clockwise (the Linux FF level's
// positive direction, which hid-tmff2 passes through).
//
// Input report (PS3 normal mode, report id 0x07, 15 bytes as hidapi returns them, per hid-tmff2's fixed
// report descriptor): b0 = 0x07, wheel u16 LE b1..b2 (centre 0x8000), brake b3..b4, throttle b5..b6,
// clutch b7..b8 (10-bit, 0..1023), b9..b10 unused, 13 buttons from bit 88 (b11), hat = b14 & 0x0f.
// Pedals are taken to read 1023 released and 0 floored, as the PS4-mode capture in hid-tmff2's docs
// shows for its 16-bit pedals; the input.json "invert" flag corrects a set that reads the other way.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "clearway/input/wheel_model.hpp"

namespace cw::input {

using T300rsReport = std::array<std::uint8_t, 64>;

inline constexpr int kT300rsMaxRangeDeg = 1080;
inline constexpr std::int16_t kT300rsMaxLevel = 16381;

T300rsReport t300rs_open();
T300rsReport t300rs_gain(std::uint8_t gain);
std::array<T300rsReport, 2> t300rs_autocentre(std::uint16_t strength);
T300rsReport t300rs_set_range(int degrees);
T300rsReport t300rs_upload_constant(std::int16_t level);
T300rsReport t300rs_play_constant();
T300rsReport t300rs_modify_constant(std::int16_t level);
T300rsReport t300rs_stop_constant();
std::int16_t t300rs_force_level(float fraction);  // -1..1 (clamped; NaN is no force)

bool parse_t300rs_report(std::span<const std::uint8_t> report, WheelState& out);

}  // namespace cw::input
