#include "clearway/input/thrustmaster_t300rs.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace cw::input {

namespace {

constexpr std::uint8_t kReportId = 0x60;
constexpr std::uint8_t kEffectSlot = 0x01;  // hid-tmff2 sends the Linux effect id + 1

T300rsReport report(std::initializer_list<std::uint8_t> head) {
  T300rsReport r{};
  r[0] = kReportId;
  std::size_t i = 1;
  for (std::uint8_t b : head) r[i++] = b;
  return r;
}

std::uint8_t lo(int v) {
  return static_cast<std::uint8_t>(static_cast<unsigned>(v) & 0xffu);
}
std::uint8_t hi(int v) {
  return static_cast<std::uint8_t>((static_cast<unsigned>(v) >> 8) & 0xffu);
}

std::uint16_t u16(std::span<const std::uint8_t> r, std::size_t at) {
  return static_cast<std::uint16_t>(r[at] | (r[at + 1] << 8));
}

float pedal10(std::uint16_t raw) {
  return std::clamp(1.0f - static_cast<float>(std::min<std::uint16_t>(raw, 1023)) / 1023.0f, 0.0f, 1.0f);
}

}  // namespace

T300rsReport t300rs_open() {
  return report({0x01, 0x05});
}

T300rsReport t300rs_gain(std::uint8_t gain) {
  return report({0x02, gain});
}

std::array<T300rsReport, 2> t300rs_autocentre(std::uint16_t strength) {
  return {report({0x08, 0x04, 0x01, 0x00}), report({0x08, 0x03, lo(strength), hi(strength)})};
}

T300rsReport t300rs_set_range(int degrees) {
  const int scaled = std::clamp(degrees, 40, kT300rsMaxRangeDeg) * 0x3c;
  return report({0x08, 0x11, lo(scaled), hi(scaled)});
}

T300rsReport t300rs_upload_constant(std::int16_t level) {
  T300rsReport r = report({0x00, kEffectSlot, 0x6a, lo(level), hi(level)});
  // r[6..13]: envelope (attack length/level, fade length/level) = 0; r[14] = 0.
  r[15] = 0x4f;  // timing block start marker
  r[16] = 0xff;  // duration 0xffff: until stopped
  r[17] = 0xff;
  // r[18..19] = 0, r[20..21] = start delay 0, r[22] = 0
  r[23] = 0xff;  // end marker 0xffff
  r[24] = 0xff;
  return r;
}

T300rsReport t300rs_play_constant() {
  return report({0x00, kEffectSlot, 0x89, 0x41, 0x00, 0x00});
}

T300rsReport t300rs_modify_constant(std::int16_t level) {
  return report({0x00, kEffectSlot, 0x0a, lo(level), hi(level)});
}

T300rsReport t300rs_stop_constant() {
  return report({0x00, kEffectSlot, 0x89, 0x00});
}

std::int16_t t300rs_force_level(float fraction) {
  if (!(fraction == fraction)) fraction = 0.0f;  // NaN
  const float f = std::clamp(fraction, -1.0f, 1.0f);
  return static_cast<std::int16_t>(std::lround(static_cast<float>(kT300rsMaxLevel) * f));
}

bool parse_t300rs_report(std::span<const std::uint8_t> r, WheelState& out) {
  if (r.size() < 15 || r[0] != 0x07) return false;
  WheelState s;
  s.raw_steer = u16(r, 1);
  s.steer = std::clamp((static_cast<float>(s.raw_steer) - 32768.0f) / 32767.0f, -1.0f, 1.0f);
  s.brake = pedal10(u16(r, 3));
  s.throttle = pedal10(u16(r, 5));
  s.clutch = pedal10(u16(r, 7));
  s.buttons = static_cast<std::uint32_t>(r[11] | (r[12] << 8)) & 0x1fffu;
  const std::uint8_t hat = r[14] & 0x0f;
  s.hat = hat <= 7 ? static_cast<std::int8_t>(hat) : -1;
  out = s;
  return true;
}

}  // namespace cw::input
