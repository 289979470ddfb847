#include "clearway/input/calibration.hpp"

#include <algorithm>
#include <cmath>

namespace cw::input {

namespace {

float cut_dead_zone(float v, float dead_zone) {
  const float dz = std::clamp(dead_zone, 0.0f, 0.9f);
  const float mag = std::fabs(v);
  if (mag <= dz) return 0.0f;
  return std::copysign((mag - dz) / (1.0f - dz), v);
}

}  // namespace

float calibrate_steer(const AxisCalibration& cal, float raw) {
  float v = 0.0f;
  if (raw >= cal.centre) {
    const float span = cal.max - cal.centre;
    v = span > 1e-6f ? (raw - cal.centre) / span : 0.0f;
  } else {
    const float span = cal.centre - cal.min;
    v = span > 1e-6f ? (raw - cal.centre) / span : 0.0f;
  }
  v = std::clamp(v, -1.0f, 1.0f);
  v = cut_dead_zone(v, cal.dead_zone);
  return cal.invert ? -v : v;
}

float calibrate_pedal(const AxisCalibration& cal, float raw) {
  const float r = cal.invert ? 1.0f - raw : raw;
  const float span = cal.max - cal.min;
  float v = span > 1e-6f ? (r - cal.min) / span : 0.0f;
  v = std::clamp(v, 0.0f, 1.0f);
  return cut_dead_zone(v, cal.dead_zone);
}

AxisCalibration default_steer_calibration() {
  return AxisCalibration{-1.0f, 1.0f, 0.0f, 0.0f, false};
}

AxisCalibration default_pedal_calibration() {
  return AxisCalibration{0.0f, 1.0f, 0.0f, 0.02f, false};
}

}  // namespace cw::input
