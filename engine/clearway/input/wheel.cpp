#include "clearway/input/wheel.hpp"

#include <array>

#include "clearway/input/force_feedback.hpp"
#include "clearway/input/logitech_classic.hpp"
#include "clearway/input/thrustmaster_t300rs.hpp"

namespace cw::input {

Wheel::Wheel(std::unique_ptr<HidDevice> device, WheelModel model, std::string path,
             const ForceFeedbackSettings& ffb)
    : device_(std::move(device)), model_(model), path_(std::move(path)), ffb_(ffb) {
  if (model_ == WheelModel::thrustmaster_t300rs) {
    const auto centre_off = t300rs_autocentre(0);
    ok_ = write(t300rs_open()) && write(t300rs_gain(0xff)) && write(centre_off[0]) && write(centre_off[1]) &&
          write(t300rs_set_range(ffb_.range_deg)) && write(t300rs_upload_constant(0)) &&
          write(t300rs_play_constant());
    last_force_ = 0;
  } else {
    ok_ = write(logitech_autocentre_off()) && write(logitech_set_range(ffb_.range_deg)) &&
          write(logitech_constant_force(0.0f));
    last_force_ = 0x80;
  }
}

Wheel::~Wheel() {
  if (ok_) release_force();
}

bool Wheel::write(std::span<const std::uint8_t> bytes) {
  if (device_->write(bytes) < 0) {
    ok_ = false;
    error_ = device_->error();
    return false;
  }
  return true;
}

bool Wheel::poll() {
  if (!ok_) return false;
  // The largest report of the supported wheels is 15 bytes (T300RS); leave room for unknown extras.
  std::array<std::uint8_t, 64> buffer{};
  for (int i = 0; i < 256; ++i) {  // bounded: a flood of reports cannot stall the frame
    const int n = device_->read(buffer, 0);
    if (n < 0) {
      ok_ = false;
      error_ = device_->error();
      return false;
    }
    if (n == 0) break;
    if (parse_wheel_report(model_, std::span<const std::uint8_t>(buffer.data(), static_cast<std::size_t>(n)),
                           state_))
      ++reports_read_;
  }
  return true;
}

bool Wheel::send_torque(float torque_nm) {
  if (!ok_) return false;
  if (force_released_ && model_ == WheelModel::thrustmaster_t300rs && !write(t300rs_play_constant()))
    return false;
  force_released_ = false;
  const float fraction = torque_to_force_fraction(torque_nm, ffb_);
  if (model_ == WheelModel::thrustmaster_t300rs) {
    const std::int16_t level = t300rs_force_level(fraction);
    if (level == last_force_) return true;
    last_force_ = level;
    return write(t300rs_modify_constant(level));
  }
  const std::uint8_t byte = logitech_force_byte(fraction);
  if (byte == last_force_) return true;
  last_force_ = byte;
  return write(logitech_constant_force(fraction));
}

void Wheel::release_force() {
  if (!ok_ || force_released_) return;
  force_released_ = true;
  // A failed write marks the wheel lost (write()), and an unplugged wheel has no force left to release.
  if (model_ == WheelModel::thrustmaster_t300rs) {
    if (write(t300rs_modify_constant(0))) write(t300rs_stop_constant());
  } else {
    write(logitech_constant_force(0.0f));
  }
  last_force_ = 0x7fffffff;
}

Status switch_to_native_mode(HidDevice& device, WheelModel model) {
  const auto commands = logitech_native_mode_switch(model);
  if (commands.empty())
    return {Errc::bad_value, std::string(wheel_name(model)) + ": has no native-mode switch"};
  for (const auto& c : commands)
    if (device.write(c) < 0)
      return {Errc::unavailable, std::string(wheel_name(model)) + ": mode switch failed: " + device.error()};
  return Status::ok();
}

}  // namespace cw::input
