#include "clearway/input/logitech_classic.hpp"

#include <algorithm>
#include <cmath>

namespace cw::input {

namespace {

LogitechReport command(std::uint8_t b0, std::uint8_t b1 = 0, std::uint8_t b2 = 0, std::uint8_t b3 = 0,
                       std::uint8_t b4 = 0) {
  return LogitechReport{0x00, b0, b1, b2, b3, b4, 0x00, 0x00};
}

// Pedals report 0xff at rest and 0x00 fully pressed.
float pedal(std::uint8_t raw) {
  return static_cast<float>(0xff - raw) / 255.0f;
}

float axis14(std::uint16_t raw) {
  return std::clamp((static_cast<float>(raw) - 8192.0f) / 8191.0f, -1.0f, 1.0f);
}

float axis16(std::uint16_t raw) {
  return std::clamp((static_cast<float>(raw) - 32768.0f) / 32767.0f, -1.0f, 1.0f);
}

std::uint32_t bits(std::span<const std::uint8_t> r, int first_bit, int count) {
  std::uint32_t out = 0;
  for (int i = 0; i < count; ++i) {
    const int bit = first_bit + i;
    if ((r[static_cast<std::size_t>(bit / 8)] >> (bit % 8)) & 1u) out |= 1u << i;
  }
  return out;
}

std::int8_t hat_of(std::uint8_t nibble) {
  return nibble <= 7 ? static_cast<std::int8_t>(nibble) : -1;
}

}  // namespace

LogitechReport logitech_autocentre_off() {
  return command(0xf5);
}

LogitechReport logitech_set_range(int degrees) {
  const int d = std::clamp(degrees, 40, kLogitechMaxRangeDeg);
  return command(0xf8, 0x81, static_cast<std::uint8_t>(d & 0xff), static_cast<std::uint8_t>(d >> 8));
}

std::uint8_t logitech_force_byte(float fraction) {
  if (!(fraction == fraction)) fraction = 0.0f;  // NaN
  const float f = std::clamp(fraction, -1.0f, 1.0f);
  return static_cast<std::uint8_t>(0x80 + static_cast<int>(std::lround(127.0f * f)));
}

LogitechReport logitech_constant_force(float fraction) {
  return command(0x11, 0x08, logitech_force_byte(fraction), 0x80);
}

std::vector<LogitechReport> logitech_native_mode_switch(WheelModel target) {
  const LogitechReport revert_on_reset = command(0xf8, 0x0a);
  switch (target) {
    case WheelModel::logitech_g29:
      return {revert_on_reset, command(0xf8, 0x09, 0x05, 0x01, 0x01)};
    case WheelModel::logitech_g27:
      return {revert_on_reset, command(0xf8, 0x09, 0x04, 0x01, 0x00)};
    case WheelModel::logitech_dfgt:
      return {revert_on_reset, command(0xf8, 0x09, 0x03, 0x01, 0x00)};
    case WheelModel::logitech_g25:
      return {command(0xf8, 0x10)};
    case WheelModel::thrustmaster_t300rs:
      break;
  }
  return {};
}

bool parse_logitech_report(WheelModel model, std::span<const std::uint8_t> r, WheelState& out) {
  WheelState s;
  switch (model) {
    case WheelModel::logitech_g29:
      if (r.size() < 12) return false;
      s.raw_steer = static_cast<std::uint16_t>(r[4] | (r[5] << 8));
      s.steer = axis16(s.raw_steer);
      s.throttle = pedal(r[6]);
      s.brake = pedal(r[7]);
      s.clutch = pedal(r[8]);
      s.buttons = bits(r, 4, 25);
      break;
    case WheelModel::logitech_g27:
    case WheelModel::logitech_g25:
      if (r.size() < 11) return false;
      s.raw_steer = static_cast<std::uint16_t>((r[4] << 6) | (r[3] >> 2));
      s.steer = axis14(s.raw_steer);
      s.throttle = pedal(r[5]);
      s.brake = pedal(r[6]);
      s.clutch = pedal(r[7]);
      s.buttons = bits(r, 4, model == WheelModel::logitech_g27 ? 22 : 19);
      break;
    case WheelModel::logitech_dfgt:
      if (r.size() < 8) return false;
      s.raw_steer = static_cast<std::uint16_t>(r[4] | ((r[5] & 0x3f) << 8));
      s.steer = axis14(s.raw_steer);
      s.throttle = pedal(r[6]);
      s.brake = pedal(r[7]);
      s.clutch = 0.0f;
      s.buttons = bits(r, 4, 21);
      break;
    case WheelModel::thrustmaster_t300rs:
      return false;
  }
  s.hat = hat_of(r[0] & 0x0f);
  out = s;
  return true;
}

}  // namespace cw::input
