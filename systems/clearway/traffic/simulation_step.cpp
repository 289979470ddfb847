// One step of the traffic simulation (simulation.hpp): IDM accelerations from each car's leader (Treiber
// et al. 2000), MOBIL lane-change decisions (Kesting et al. 2007) staggered over the cars, and the
// integration of speed, position and the lateral move, with cars passing into the next lane of their route.
#include "clearway/traffic/sim_state.hpp"

namespace cw::traffic {

void TrafficSim::Impl::accelerations() {
  for (std::size_t c = 0; c < acc.size(); ++c) acc[c] = kInf;
  for (std::size_t n = 0; n < lists.size(); ++n) {
    const std::vector<std::uint32_t>& ln = lists[n];
    for (std::size_t j = 0; j < ln.size(); ++j) {
      const std::uint32_t c = ln[j];
      if (flags[c] & kExternal) continue;
      const double a = idm(c, find_leader(c, static_cast<int>(n), j + 1, u[c]));
      if (a < acc[c]) acc[c] = a;
    }
  }
  for (std::size_t c = 0; c < acc.size(); ++c)
    if (acc[c] == kInf) acc[c] = 0.0;  // external, dead, or on no lane
}

bool TrafficSim::Impl::try_change(std::uint32_t c, std::size_t j) {
  const int n = lane[c];
  const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
  const VehicleParams& p = par(c);
  // The move must end in this lane section, where the two lanes run side by side, except off a lane
  // that ends here: there the car leaves the ending lane behind as it crosses into the next section.
  if (!li.next.empty() && li.length - u[c] < v[c] * p.lane_change_s + 10.0) return false;
  if (u[c] < len[c]) return false;  // the rear is still in the lane before

  const Leader old_leader = find_leader(c, n, j + 1, u[c]);
  const Follower old_follower = find_follower(n, j - 1, u[c] - len[c], c);
  double old_follower_now = 0, old_follower_after = 0;
  if (old_follower.car != kNone && is_ai(old_follower.car)) {
    const std::uint32_t o = old_follower.car;
    old_follower_now = acc[o];
    old_follower_after = idm(o, {old_follower.gap + len[c] + old_leader.gap, old_leader.speed});
  }

  int best_target = -1;
  double best_gain = -kInf;
  std::size_t best_index = 0;
  double best_self = 0, best_nf = 0;
  std::uint32_t best_follower = kNone;
  for (const Side side : {Side::left, Side::right}) {
    const int t = side == Side::left ? li.left : li.right;
    if (t < 0) continue;
    const std::size_t k = lower_index(t, u[c]);
    const Leader leader = find_leader(c, t, k, u[c]);
    if (leader.gap < kMinChangeGap) continue;
    const Follower f = find_follower(t, k - 1, u[c] - len[c], c);
    if (f.gap < kMinChangeGap) continue;
    MobilInput in;
    in.self_now = acc[c];
    in.self_after = idm(c, leader);
    in.old_follower_now = old_follower_now;
    in.old_follower_after = old_follower_after;
    if (f.car != kNone) {
      const Leader me{f.gap, v[c]};
      if (is_ai(f.car)) {
        in.new_follower_now = acc[f.car];
        in.new_follower_after = idm(f.car, me);
      } else {
        // The player (or a released car) behind: only the safety criterion counts, with car parameters.
        const double a = idm_external(f.car, me);
        if (a < -p.mobil.b_safe) continue;
      }
    }
    if (!mobil_should_change(p.mobil, in, side)) continue;
    const double gain = mobil_incentive(p.mobil, in) + (side == Side::right ? p.mobil.bias_right : 0.0);
    if (gain > best_gain) {
      best_gain = gain;
      best_target = t;
      best_index = k;
      best_self = in.self_after;
      best_nf = in.new_follower_after;
      best_follower = f.car;
    }
  }
  if (best_target < 0) return false;
  const double s = s_of(n, u[c] - 0.5 * len[c]);
  lat0[c] = li.dir * (centre_t(n, s) - centre_t(best_target, s));
  lat[c] = lat0[c];
  lc_t[c] = 0.0;
  from[c] = n;
  lane[c] = best_target;
  std::vector<std::uint32_t>& lt = lists[static_cast<std::size_t>(best_target)];
  lt.insert(lt.begin() + static_cast<std::ptrdiff_t>(best_index), c);
  // Both now see the change in this step's integration.
  acc[c] = std::min(acc[c], best_self);
  if (best_follower != kNone && is_ai(best_follower))
    acc[best_follower] = std::min(acc[best_follower], best_nf);
  ++changes;
  return true;
}

void TrafficSim::Impl::lane_change_decisions(double dt) {
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(config.mobil_interval / dt)));
  // This step's share of the cars: the slots c with (steps + c) mod every = 0, in slot order.
  const std::uint64_t first = (every - steps % every) % every;
  for (std::uint64_t slot = first; slot < u.size(); slot += every) {
    const auto c = static_cast<std::uint32_t>(slot);
    if (!is_ai(c) || lane[c] < 0 || lc_t[c] >= 0.0 || cooldown[c] > 0.0) continue;
    const LaneInfo& li = lanes[static_cast<std::size_t>(lane[c])];
    if (li.left < 0 && li.right < 0) continue;
    const std::size_t j = index_in(lane[c], c);
    if (j == kNone) continue;
    try_change(c, j);  // true when it started a lane change (counted in lane_changes())
  }
}

void TrafficSim::Impl::integrate(double dt) {
  for (std::uint32_t c = 0; c < u.size(); ++c) {
    if (!is_ai(c) || lane[c] < 0) continue;
    ballistic_step(u[c], v[c], acc[c], dt);
    cooldown[c] -= dt;
    if (lc_t[c] >= 0.0) {
      lc_t[c] += dt;
      const double x = lc_t[c] / par(c).lane_change_s;
      if (x >= 1.0) {
        lat[c] = 0.0;
        lc_t[c] = -1.0;
        cooldown[c] = kLaneChangeCooldown;
        if (from[c] >= 0) {
          mark(from[c]);
          from[c] = -1;
        }
      } else {
        lat[c] = lat0[c] * (1.0 - smooth5(x));
      }
    }
    while (u[c] >= lanes[static_cast<std::size_t>(lane[c])].length) {
      const int n = lane[c];
      const int m = route_next(c, n);
      if (m < 0) {  // IDM stops before a dead end; this only guards against overshoot
        u[c] = lanes[static_cast<std::size_t>(n)].length;
        v[c] = 0.0;
        break;
      }
      u[c] -= lanes[static_cast<std::size_t>(n)].length;
      mark(n);
      mark(m);
      lists[static_cast<std::size_t>(m)].push_back(c);
      prev_lane[c] = n;
      lane[c] = m;
      update_v0(c);
      if (from[c] >= 0) {
        // The lane being left continues beside the new lane, or the car stops occupying it.
        const int fm = route_next(c, from[c]);
        mark(from[c]);
        const LaneInfo& lm = lanes[static_cast<std::size_t>(m)];
        if (fm >= 0 && (lm.left == fm || lm.right == fm)) {
          from[c] = fm;
          mark(fm);
          lists[static_cast<std::size_t>(fm)].push_back(c);
        } else {
          from[c] = -1;
        }
      }
    }
  }
}

}  // namespace cw::traffic
