#include "clearway/game/scripted_driver.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace cw::game {
namespace {

constexpr double kKmh = 1.0 / 3.6;
constexpr double kLaneWidthM = 3.5;  // the lane change's sideways aim, about one lane
constexpr double kStoppedMps = 0.3;

// Pure pursuit's look-ahead: a driver looks further ahead the faster they go (m).
double lookahead(double speed) {
  return std::clamp(4.0 + 0.9 * std::abs(speed), 6.0, 40.0);
}

}  // namespace

const char* ScriptedDriver::name(Phase p) {
  switch (p) {
    case Phase::brake:
      return "brake";
    case Phase::launch:
      return "launch";
    case Phase::cruise:
      return "cruise";
    case Phase::lane_change:
      return "lane change";
    case Phase::full_brake:
      return "full brake";
    case Phase::rear_end:
      return "rear-end";
    case Phase::pressed:
      return "pressed";
    case Phase::reverse:
      return "reverse";
    case Phase::drive:
      return "drive";
  }
  return "?";
}

void ScriptedDriver::next(Phase p) {
  phase_ = p;
  in_phase_ = 0.0;
}

PlayerControls ScriptedDriver::hold_speed(const RoadScene::DriverView& v, const glm::dvec3& aim,
                                          double target_mps) const {
  PlayerControls c;
  if (v.on_lane) {
    // Pure pursuit: the bearing of the aim point, to the right positive (input +1 steers right).
    const glm::dvec3 d = aim - v.position;
    const double ahead = std::max(glm::dot(d, v.forward), 0.5), right = -glm::dot(d, v.left);
    c.steer = std::clamp(2.0 * std::atan2(right, ahead), -1.0, 1.0);
  }
  const double err = target_mps - v.speed;
  c.throttle = std::clamp(0.25 * err, 0.0, 1.0);
  c.brake = err < -0.5 ? std::clamp(-0.3 * err, 0.0, 1.0) : 0.0;
  return c;
}

PlayerControls ScriptedDriver::step(const RoadScene& scene, double dt) {
  t_ += dt;
  in_phase_ += dt;
  RoadScene::DriverView v;
  scene.driver_view(v);
  const bool stopped = std::abs(v.speed) < kStoppedMps;
  // Lane keeping towards the aim point `lateral` m to the lane's left, at the speed's look-ahead.
  auto hold = [&](double lateral, double target_mps) {
    glm::dvec3 aim{0.0};
    // No lane point that far ahead (the road ends within the look-ahead): aim straight on.
    if (!scene.lane_target(v, lookahead(v.speed), lateral, aim)) aim = v.position + v.forward * lookahead(v.speed);
    return hold_speed(v, aim, target_mps);
  };
  PlayerControls c;
  switch (phase_) {
    case Phase::brake:
      c.brake = 1.0;
      if ((stopped && in_phase_ > 0.5) || in_phase_ > 15.0) next(Phase::launch);
      break;
    case Phase::launch:
      c = hold(0.0, 200.0);
      c.throttle = 1.0;
      c.brake = 0.0;
      if (v.speed >= 80.0 * kKmh || in_phase_ > 30.0) next(Phase::cruise);
      break;
    case Phase::cruise:
      c = hold(0.0, 80.0 * kKmh);
      if (in_phase_ > 5.0) {
        next(Phase::lane_change);
        side_ = v.lanes_left > 0 ? 1.0 : -1.0;
        start_lane_ = v.lane;
        changed_ = false;
        if (v.lanes_left == 0 && v.lanes_right == 0) next(Phase::full_brake);
      }
      break;
    case Phase::lane_change: {
      // Aim one lane over until the car is in the next lane, then at that lane's centre; after 4 s
      // there, the same back.
      if (!changed_ && v.on_lane && v.lane != start_lane_) {
        changed_ = true;
        changed_at_ = in_phase_;
      }
      const bool going_back = changed_ && in_phase_ - changed_at_ > 4.0;
      if (going_back && !returning_) {
        returning_ = true;
        start_lane_ = v.lane;
        side_ = -side_;
        changed_ = false;
      }
      const double aim = !changed_ ? side_ * std::min(kLaneWidthM, kLaneWidthM * in_phase_ / 2.0) : 0.0;
      c = hold(aim, 80.0 * kKmh);
      if ((returning_ && changed_) || in_phase_ > 25.0) {
        returning_ = false;
        next(Phase::full_brake);
      }
      break;
    }
    case Phase::full_brake:
      c.brake = 1.0;
      c.steer = hold(0.0, 0.0).steer;
      if (stopped && in_phase_ > 0.5) {
        next(Phase::rear_end);
        handovers_at_start_ = scene.handovers();
      }
      break;
    case Phase::rear_end: {
      // 30 km/h faster than the car ahead once it is in sight; 50 km/h while looking for one.
      c = hold(0.0, v.leader_gap < 300.0 ? v.leader_speed + 30.0 * kKmh : 50.0 * kKmh);
      if (scene.handovers() > handovers_at_start_) {
        rear_ended_ = true;
        next(Phase::pressed);
      } else if (in_phase_ > 60.0) {
        next(Phase::pressed);
      }
      break;
    }
    case Phase::pressed:
      c.throttle = 0.15;
      if (in_phase_ > 30.0) {
        next(Phase::reverse);
        reverse_selected_ = false;
      }
      break;
    case Phase::reverse:
      if (!reverse_selected_) {
        c.brake = 1.0;
        if (stopped && in_phase_ > 0.5) {
          c.gear_down = true;  // at a standstill "down" selects reverse
          reverse_selected_ = true;
          reverse_from_ = in_phase_;
        }
      } else if (in_phase_ - reverse_from_ < 4.0) {
        c.throttle = 0.5;
      } else {
        c.brake = 1.0;
        if (stopped) {
          c.gear_up = true;  // drive again
          next(Phase::drive);
        }
      }
      if (in_phase_ > 30.0) next(Phase::drive);
      break;
    case Phase::drive: {
      // 60 km/h in lane, following the car ahead as a driver would: no faster than closes the gap to
      // a safe one (4 m plus 1.2 s of the own speed) over 2 s, so a queue ahead is met at its speed.
      double target = 60.0 * kKmh;
      if (v.leader_gap < 1e8) {
        const double safe = 4.0 + 1.2 * std::max(v.speed, 0.0);
        target = std::min(target, std::max(0.0, v.leader_speed + (v.leader_gap - safe) / 2.0));
      }
      c = hold(0.0, target);
      if (target < 0.5 && v.speed < 1.0) c.brake = std::max(c.brake, 0.5);  // hold still in a queue
      break;
    }
  }
  return c;
}

}  // namespace cw::game
