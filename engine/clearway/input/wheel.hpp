// One opened steering wheel: its set-up, input polling and constant-force output over a HidDevice.
//
// On connect: autocentre off (so the game's force is the only one), range set (900° by default), and the
// constant force zeroed (Logitech) or the constant effect uploaded and started at zero (T300RS). Torque
// commands are sent only when the output bytes change, so an unchanged torque costs no USB traffic.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "clearway/input/hid_backend.hpp"
#include "clearway/input/input_config.hpp"
#include "clearway/input/wheel_model.hpp"

namespace cw::input {

class Wheel {
 public:
  // Takes an opened device of `model` in native mode and sends the set-up commands. `ok()` is false when a
  // write failed (the wheel went away during set-up).
  Wheel(std::unique_ptr<HidDevice> device, WheelModel model, std::string path,
        const ForceFeedbackSettings& ffb);
  ~Wheel();
  Wheel(const Wheel&) = delete;
  Wheel& operator=(const Wheel&) = delete;

  // Reads every pending input report without waiting; state() is the newest. Returns false once the device
  // has failed (unplugged): the wheel is then dead and should be dropped.
  bool poll();
  // Torque at the rim, N·m, positive clockwise (force_feedback.hpp). Returns false on a write failure.
  bool send_torque(float torque_nm);
  // Zero force (and stop the T300RS effect). Called by the destructor while the device still answers.
  void release_force();

  bool ok() const { return ok_; }
  const WheelState& state() const { return state_; }
  WheelModel model() const { return model_; }
  const std::string& path() const { return path_; }
  const std::string& error() const { return error_; }
  int reports_read() const { return reports_read_; }

 private:
  bool write(std::span<const std::uint8_t> bytes);

  std::unique_ptr<HidDevice> device_;
  WheelModel model_;
  std::string path_;
  ForceFeedbackSettings ffb_;
  WheelState state_;
  bool ok_ = true;
  bool force_released_ = false;
  int last_force_ = 0x7fffffff;  // the last force byte/level sent; an impossible value forces the first send
  int reports_read_ = 0;
  std::string error_;
};

// Sends the native-mode switch to a classic Logitech wheel that enumerated in compatibility mode. The
// wheel then disconnects and comes back with its native product id. A failure names the wheel: bad_value
// for a model without the switch, unavailable when the device refuses the write.
Status switch_to_native_mode(HidDevice& device, WheelModel model);

}  // namespace cw::input
