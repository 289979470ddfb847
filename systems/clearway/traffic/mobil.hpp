// MOBIL, "Minimizing Overall Braking Induced by Lane changes": the lane-change decision of every AI car.
//
// Kesting, Treiber & Helbing, "General lane-changing model MOBIL for car-following models", Transportation
// Research Record 1999 (2007) 86–94. A car c considers a neighbouring lane. With the IDM accelerations
// (m/s²) a before and ã after the change, of c itself, of its new follower n in the target lane and of
// its old follower o in the present lane:
//   safety:     ã_n ≥ −b_safe  and  ã_c ≥ −b_safe    (nobody has to brake harder than b_safe)
//   incentive:  ã_c − a_c + p·[(ã_n − a_n) + (ã_o − a_o)] > Δa_th + Δa_bias   (to the left)
//               ã_c − a_c + p·[(ã_n − a_n) + (ã_o − a_o)] ≥ Δa_th − Δa_bias   (to the right)
// The keep-right bias Δa_bias makes a change to the right easier than one to the left (the paper's
// asymmetric, European rule); with the default Δa_th = Δa_bias a car returns right as soon as it loses
// nothing, and leaves it only for a gain of 2·Δa_bias, so it never oscillates.
#pragma once

#include <string>

#include "clearway/platform/status.hpp"

namespace cw::traffic {

struct MobilParams {
  double politeness = 0.2;  // p: weight of the followers' gain (0 egoistic … 1 altruistic), 0.1–0.5
  double b_safe = 4.0;      // largest deceleration imposed on anyone (m/s²)
  double threshold = 0.2;   // Δa_th: the least advantage worth a change (m/s²)
  double bias_right = 0.2;  // Δa_bias: the keep-right bias (m/s²)
};

// Errc::bad_value, with a message naming the bad field, unless every value is finite, and positive except
// the bias.
Status validate(const MobilParams& p);

enum class Side : unsigned char { left, right };

// The accelerations (m/s²) MOBIL weighs. A missing follower has both values 0 (it gains nothing).
struct MobilInput {
  double self_now = 0, self_after = 0;
  double new_follower_now = 0, new_follower_after = 0;
  double old_follower_now = 0, old_follower_after = 0;
};

bool mobil_safe(const MobilParams& p, const MobilInput& in);
// The left-hand side of the incentive criterion (m/s²).
double mobil_incentive(const MobilParams& p, const MobilInput& in);
// Safety and incentive together: true when the car should change to `side`.
bool mobil_should_change(const MobilParams& p, const MobilInput& in, Side side);

}  // namespace cw::traffic
