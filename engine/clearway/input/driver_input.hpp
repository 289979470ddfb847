// DriverInput: what the driver asks of the car in one simulation step, whatever device it came from.
//
// Axes are normalised and calibrated (calibration.hpp); buttons that trigger an action are edges: true in the
// one frame the button went down, so a held key does not shift twice. The game hands a frame's edges to the
// first fixed step of that frame only (a replay log stores one DriverInput per step, recording.hpp).
#pragma once

#include <cstdint>

namespace cw::input {

// gear_select value when no H-shifter gear is engaged (sequential play, or shifter in neutral gate).
inline constexpr std::int8_t kNoGearSelect = -128;

struct DriverInput {
  float steer = 0.0f;     // -1 full left .. +1 full right, a fraction of the wheel's lock (900 deg on wheels)
  float throttle = 0.0f;  // 0 released .. 1 floored
  float brake = 0.0f;     // 0 released .. 1 full pedal
  float clutch = 0.0f;    // 0 pedal up (engaged) .. 1 pedal down (disengaged)
  std::int8_t gear_select = kNoGearSelect;  // H-shifter: -1 reverse, 0 neutral, 1..7; kNoGearSelect = none
  bool gear_up = false;                     // edge: sequential shift up
  bool gear_down = false;                   // edge: sequential shift down
  bool handbrake = false;                   // level: held
  bool reset = false;                       // edge: put the car back on its lane
  bool pause = false;                       // edge: toggle pause
  bool camera_next = false;                 // edge: cycle the camera
  bool camera_prev = false;                 // edge: cycle the camera backwards

  friend bool operator==(const DriverInput&, const DriverInput&) = default;
};

// Bit flags of the boolean fields, in this order, as stored in a recording (recording.hpp).
enum DriverInputFlag : std::uint32_t {
  kFlagGearUp = 1u << 0,
  kFlagGearDown = 1u << 1,
  kFlagHandbrake = 1u << 2,
  kFlagReset = 1u << 3,
  kFlagPause = 1u << 4,
  kFlagCameraNext = 1u << 5,
  kFlagCameraPrev = 1u << 6,
  kFlagAll = (1u << 7) - 1,
};

inline std::uint32_t pack_flags(const DriverInput& in) {
  return (in.gear_up ? kFlagGearUp : 0u) | (in.gear_down ? kFlagGearDown : 0u) |
         (in.handbrake ? kFlagHandbrake : 0u) | (in.reset ? kFlagReset : 0u) | (in.pause ? kFlagPause : 0u) |
         (in.camera_next ? kFlagCameraNext : 0u) | (in.camera_prev ? kFlagCameraPrev : 0u);
}

inline void unpack_flags(std::uint32_t flags, DriverInput& in) {
  in.gear_up = (flags & kFlagGearUp) != 0;
  in.gear_down = (flags & kFlagGearDown) != 0;
  in.handbrake = (flags & kFlagHandbrake) != 0;
  in.reset = (flags & kFlagReset) != 0;
  in.pause = (flags & kFlagPause) != 0;
  in.camera_next = (flags & kFlagCameraNext) != 0;
  in.camera_prev = (flags & kFlagCameraPrev) != 0;
}

}  // namespace cw::input
