// Steering wheels this engine speaks to over hidapi: their USB ids, names, and the normalised state that
// every model's input report is parsed into.
//
// Logitech G29, G27, G25 and Driving Force GT share the "classic" Logitech protocol (logitech_classic.hpp);
// the Thrustmaster T300RS has its own (thrustmaster_t300rs.hpp). The G920 and the Xbox/PC G923 speak HID++
// and are not supported here. Ids: Linux drivers/hid/hid-ids.h and hid-lg4ff.c (Logitech), hid-tmff2
// (Thrustmaster).
#pragma once

#include <cstdint>
#include <optional>
#include <span>

namespace cw::input {

enum class WheelModel : std::uint8_t {
  logitech_g29,
  logitech_g27,
  logitech_g25,
  logitech_dfgt,
  thrustmaster_t300rs
};

inline constexpr std::uint16_t kVendorLogitech = 0x046d;
inline constexpr std::uint16_t kVendorThrustmaster = 0x044f;

inline constexpr std::uint16_t kProductG29 = 0xc24f;  // native mode (after the mode switch)
inline constexpr std::uint16_t kProductG27 = 0xc29b;
inline constexpr std::uint16_t kProductG25 = 0xc299;
inline constexpr std::uint16_t kProductDfgt = 0xc29a;
// Compatibility mode: every classic Logitech wheel first enumerates as a Driving Force EX and is told apart
// by its bcdDevice (hid_device_info::release_number), as hid-lg4ff's lg4ff_identify_multimode_wheel does.
inline constexpr std::uint16_t kProductDrivingForceEx = 0xc294;
inline constexpr std::uint16_t kProductT300rsPs3 = 0xb66e;     // PS3 normal mode
inline constexpr std::uint16_t kProductT300rsPs3Adv = 0xb66f;  // PS3 advanced mode (F1 rim)

struct WheelIdentity {
  WheelModel model;
  bool compatibility_mode;  // true: enumerates as a DF-EX; send the native-mode switch and wait for replug
};

// The wheel behind a HID vendor/product/release triple, or nullopt for anything else.
std::optional<WheelIdentity> identify_wheel(std::uint16_t vendor_id, std::uint16_t product_id,
                                            std::uint16_t release_number);

// "Logitech G29", "Thrustmaster T300RS", ...: the name used in HUD notices.
const char* wheel_name(WheelModel model);

// The wheel's peak rim torque in N·m, for documentation and defaults (manufacturer figures, approximate).
float wheel_peak_torque_nm(WheelModel model);

// One input report, normalised but not yet calibrated (calibration.hpp).
struct WheelState {
  float steer = 0.0f;     // -1 full left .. +1 full right of the device's full scale (0 = centre)
  float throttle = 0.0f;  // 0 released .. 1 pressed
  float brake = 0.0f;
  float clutch = 0.0f;          // 0 on wheels without a clutch pedal (DFGT)
  std::uint32_t buttons = 0;    // bit i = button i (0-based, in report order)
  std::int8_t hat = -1;         // 0 up, 1 up-right, ... 7 up-left; -1 centred
  std::uint16_t raw_steer = 0;  // the steering axis as reported, for calibration screens
};

// Parses one input report as hidapi returns it (no report id byte for the Logitech wheels, whose reports
// are unnumbered; the T300RS's numbered report starts with its id 0x07). Returns false, leaving `out` as it
// was, when the report has the wrong size or id for the model.
bool parse_wheel_report(WheelModel model, std::span<const std::uint8_t> report, WheelState& out);

// Button roles on each model (0-based report bit numbers, -1 = none). From the Linux button order of each
// wheel; the G25/G27/DFGT/T300RS roles are unverified on hardware here.
struct WheelButtonMap {
  int gear_up, gear_down, reset, pause, camera_next, handbrake;
  int shifter_first;  // H-shifter gear 1 .. 6 on consecutive bits from here, reverse after them; -1 = none
};
WheelButtonMap wheel_button_map(WheelModel model);

}  // namespace cw::input
