// Calibration and dead zones: raw device axes to DriverInput ranges.
//
// Raw values are already normalised by the device parser (wheel_report.hpp, gamepad.hpp): the steering axis
// is -1..1 over the device's full scale, pedals are 0 released .. 1 pressed as the protocol reports them.
// Calibration works in those normalised units, so one config fits every wheel model.
#pragma once

namespace cw::input {

struct AxisCalibration {
  float min = 0.0f;        // raw value at the low end of travel (steer: full left; pedal: released)
  float max = 1.0f;        // raw value at the high end (steer: full right; pedal: fully pressed)
  float centre = 0.0f;     // steer only: raw value with the wheel straight
  float dead_zone = 0.0f;  // fraction of travel, 0..0.9: around the centre for steer, at rest for pedals
  bool invert = false;     // steer: mirror left/right; pedal: raw 1 means released
};

// Steering: raw -1..1 → -1..1. Each side of the centre is scaled on its own (min..centre → -1..0,
// centre..max → 0..1), then the dead zone is cut out and the rest rescaled so the output stays continuous.
float calibrate_steer(const AxisCalibration& cal, float raw);

// Pedal: raw 0..1 → 0..1. Inverted first (1 - raw), then min..max → 0..1, then the dead zone at rest.
float calibrate_pedal(const AxisCalibration& cal, float raw);

// Defaults: full-scale steering with no dead zone; pedals with a 2% rest dead zone against sensor noise.
AxisCalibration default_steer_calibration();
AxisCalibration default_pedal_calibration();

}  // namespace cw::input
