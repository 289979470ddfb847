#include "clearway/input/device_manager.hpp"

#include <algorithm>

#include "clearway/platform/log.hpp"

namespace cw::input {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool bit(std::uint32_t buttons, int index) {
  return index >= 0 && index < 32 && ((buttons >> index) & 1u) != 0;
}

std::uint32_t flag_if(std::uint32_t buttons, int index, std::uint32_t flag) {
  return bit(buttons, index) ? flag : 0u;
}

}  // namespace

const char* to_string(InputSource source) {
  switch (source) {
    case InputSource::keyboard:
      return "keyboard";
    case InputSource::gamepad:
      return "gamepad";
    case InputSource::joystick:
      return "joystick";
    case InputSource::wheel:
      return "wheel";
  }
  return "keyboard";
}

InputDeviceManager::InputDeviceManager(HidBackend* hid, InputConfig config, DeviceManagerOptions options)
    : hid_(hid), config_(config), options_(options) {}

InputDeviceManager::~InputDeviceManager() = default;

void InputDeviceManager::raise(std::string message, double now_s) {
  log(LogLevel::info, "input: %s", message.c_str());
  notice_ = message;
  notice_time_s_ = now_s;
  notices_.push_back(std::move(message));
}

std::string_view InputDeviceManager::notice(double now_s) const {
  if (notice_.empty() || now_s - notice_time_s_ > options_.notice_duration_s) return {};
  return notice_;
}

const char* InputDeviceManager::fallback_name(const PolledDevices& polled) const {
  if (polled.gamepad) return "gamepad";
  if (polled.joystick) return "joystick";
  return "keyboard";
}

void InputDeviceManager::set_config(const InputConfig& config) {
  config_ = config;
  wheel_.reset();  // reconnect with the new range and force settings at the next scan
  next_scan_s_ = -1e300;
}

void InputDeviceManager::drop_wheel(double now_s, const PolledDevices& polled) {
  std::string msg = wheel_name(wheel_->model());
  msg.append(" disconnected \xE2\x80\x94 using ").append(fallback_name(polled));  // U+2014 em dash
  log(LogLevel::info, "input: %s: %s", wheel_->path().c_str(), wheel_->error().c_str());
  wheel_.reset();
  raise(std::move(msg), now_s);
  next_scan_s_ = now_s + options_.rescan_interval_s;
}

void InputDeviceManager::scan_for_wheel(double now_s) {
  next_scan_s_ = now_s + options_.rescan_interval_s;
  const std::vector<HidDeviceInfo> devices = hid_->enumerate();
  // Forget paths that are gone, so a replugged device is tried (and switched) again.
  const auto listed = [&](const std::string& path) {
    return std::any_of(devices.begin(), devices.end(),
                       [&](const HidDeviceInfo& d) { return d.path == path; });
  };
  std::erase_if(mode_switched_, [&](const std::string& p) { return !listed(p); });
  std::erase_if(open_failed_, [&](const std::string& p) { return !listed(p); });

  for (const HidDeviceInfo& info : devices) {
    const auto id = identify_wheel(info.vendor_id, info.product_id, info.release_number);
    if (!id || contains(open_failed_, info.path)) continue;
    if (id->compatibility_mode && contains(mode_switched_, info.path)) continue;
    Result<std::unique_ptr<HidDevice>> opened = hid_->open(info);
    if (!opened) {
      open_failed_.push_back(info.path);
      std::string msg = wheel_name(id->model);
      msg.append(" found but cannot be opened: ").append(opened.message());
      raise(std::move(msg), now_s);
      continue;
    }
    std::unique_ptr<HidDevice> device = std::move(*opened);
    if (id->compatibility_mode) {
      mode_switched_.push_back(info.path);
      const Status switched = switch_to_native_mode(*device, id->model);
      std::string msg = wheel_name(id->model);
      if (switched)
        msg.append(": switching to native mode");
      else
        msg = switched.message();
      raise(std::move(msg), now_s);
      // The wheel re-enumerates with its native id; look again soon.
      next_scan_s_ = now_s + std::min(options_.rescan_interval_s, 0.5);
      continue;
    }
    auto wheel = std::make_unique<Wheel>(std::move(device), id->model, info.path, config_.force_feedback);
    if (!wheel->ok()) continue;  // unplugged during set-up; try again at the next scan
    wheel_ = std::move(wheel);
    device_edges_.reset();
    shifter_seen_ = false;
    std::string msg = wheel_name(id->model);
    msg.append(" connected");
    raise(std::move(msg), now_s);
    return;
  }
}

DriverInput InputDeviceManager::wheel_input() {
  const WheelState& s = wheel_->state();
  const WheelButtonMap map = wheel_button_map(wheel_->model());
  DriverInput in;
  in.steer = calibrate_steer(config_.steer, s.steer);
  in.throttle = calibrate_pedal(config_.throttle, s.throttle);
  in.brake = calibrate_pedal(config_.brake, s.brake);
  in.clutch = calibrate_pedal(config_.clutch, s.clutch);
  const std::uint32_t level =
      flag_if(s.buttons, map.gear_up, kFlagGearUp) | flag_if(s.buttons, map.gear_down, kFlagGearDown) |
      flag_if(s.buttons, map.reset, kFlagReset) | flag_if(s.buttons, map.pause, kFlagPause) |
      flag_if(s.buttons, map.camera_next, kFlagCameraNext);
  unpack_flags(device_edges_.rising(level), in);
  in.handbrake = bit(s.buttons, map.handbrake);
  if (map.shifter_first >= 0) {
    std::int8_t gear = 0;
    for (int g = 0; g < 7; ++g)
      if (bit(s.buttons, map.shifter_first + g)) gear = static_cast<std::int8_t>(g < 6 ? g + 1 : -1);
    shifter_seen_ = shifter_seen_ || gear != 0;
    // Without a shifter attached the gear bits never set: leave gear selection to the sequential buttons.
    in.gear_select = shifter_seen_ ? gear : kNoGearSelect;
  }
  return in;
}

DriverInput InputDeviceManager::update(const PolledDevices& polled, double now_s, float dt) {
  if (wheel_ && !wheel_->poll()) drop_wheel(now_s, polled);
  if (!wheel_ && hid_ != nullptr && now_s >= next_scan_s_) scan_for_wheel(now_s);

  // GLFW joysticks appear and vanish between frames; report the change when it matters to the driver.
  const bool has_gamepad = polled.gamepad.has_value(), has_joystick = polled.joystick.has_value();
  if (has_gamepad != had_gamepad_) {
    std::string msg =
        has_gamepad ? (polled.gamepad_name.empty() ? "Gamepad" : polled.gamepad_name) : "Gamepad";
    if (has_gamepad)
      msg.append(" connected");
    else
      msg.append(" disconnected \xE2\x80\x94 using ").append(wheel_ ? "wheel" : fallback_name(polled));
    raise(std::move(msg), now_s);
  } else if (has_joystick != had_joystick_ && !wheel_ && !has_gamepad) {
    std::string msg =
        has_joystick ? (polled.joystick_name.empty() ? "Joystick" : polled.joystick_name) : "Joystick";
    if (has_joystick)
      msg.append(" connected");
    else
      msg.append(" disconnected \xE2\x80\x94 using keyboard");
    raise(std::move(msg), now_s);
  }
  had_gamepad_ = has_gamepad;
  had_joystick_ = has_joystick;

  // The keyboard always runs, so its smoothing and edges stay current whichever device drives.
  const DriverInput keys = keyboard_.update(polled.keys, dt, config_.keyboard);
  DriverInput in;
  if (wheel_) {
    source_ = InputSource::wheel;
    device_name_ = wheel_name(wheel_->model());
    in = wheel_input();
  } else if (polled.gamepad) {
    if (source_ != InputSource::gamepad) device_edges_.reset();
    source_ = InputSource::gamepad;
    device_name_ = polled.gamepad_name.empty() ? "gamepad" : polled.gamepad_name;
    in = map_gamepad(*polled.gamepad, config_.gamepad, device_edges_);
  } else if (polled.joystick) {
    if (source_ != InputSource::joystick) device_edges_.reset();
    source_ = InputSource::joystick;
    device_name_ = polled.joystick_name.empty() ? "joystick" : polled.joystick_name;
    in = map_joystick(*polled.joystick, config_.joystick, config_, device_edges_);
  } else {
    source_ = InputSource::keyboard;
    device_name_ = "keyboard";
    return keys;
  }
  // Keyboard action keys work with every device.
  unpack_flags(pack_flags(in) | (pack_flags(keys) & ~static_cast<std::uint32_t>(kFlagHandbrake)) |
                   (keys.handbrake ? kFlagHandbrake : 0u),
               in);
  return in;
}

void InputDeviceManager::send_aligning_torque(float torque_nm) {
  // A failed write marks the wheel lost, and the next poll reports it with the device's error.
  if (wheel_) wheel_->send_torque(torque_nm);
}

void InputDeviceManager::release_force() {
  if (wheel_) wheel_->release_force();
}

}  // namespace cw::input
