// One step of the traffic simulation (simulation.hpp): IDM accelerations from each car's leader (Treiber
// et al. 2000), MOBIL lane-change decisions (Kesting et al. 2007) staggered over the cars, and the
// integration of speed, position and the lateral move, with cars passing into the next lane of their route.
#include "clearway/traffic/sim_state.hpp"

namespace cw::traffic {

void TrafficSim::Impl::accelerations() {
  const Direct& k = direct;
  // Every car with an entity, in row order (a slot without one is never read for its acceleration).
  for (std::uint32_t r = 0; r < rows.count; ++r) rows.speed[r].acc = kInf;
  for (std::size_t n = 0; n < lists.size(); ++n) {
    const std::vector<std::uint32_t>& ln = lists[n];
    for (std::size_t j = 0; j < ln.size(); ++j) {
      const std::uint32_t e = ln[j];  // a row: fix_lists() left no ghost entry
      const CarRef o = k.at(e);
      if (o.driver.flags & kExternal) continue;
      const Leader l = find_leader(k, e, static_cast<int>(n), j + 1, o.offset.u);
      LaneSpeed& sp = o.speed;
      const double a = idm_acceleration(params[o.driver.type].idm, sp.v0, sp.v, l.gap, sp.v - l.speed);
      if (a < sp.acc) sp.acc = a;
    }
  }
  // A car no list entry reached (external, or on no lane) gets 0: integrate() sets it, in its own walk
  // over the rows.
}

bool TrafficSim::Impl::try_change(std::uint32_t c, std::size_t j) {
  const Direct& k = direct;
  const std::uint32_t me_entry = rows.row[c];
  const CarRef self = k.at(me_entry);
  // Not written before the decision below.
  const double uc = self.offset.u, lenc = self.driver.length, vc = self.speed.v, acc_c = self.speed.acc;
  const int n = self.place.lane;
  const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
  const VehicleParams& p = par(k, c);
  // The move must end in this lane section, where the two lanes run side by side, except off a lane
  // that ends here: there the car leaves the ending lane behind as it crosses into the next section.
  if (!li.next.empty() && li.length - uc < vc * p.lane_change_s + 10.0) return false;
  if (uc < lenc) return false;  // the rear is still in the lane before

  const Leader old_leader = find_leader(k, me_entry, n, j + 1, uc);
  const Follower old_follower = find_follower(k, n, j - 1, uc - lenc, me_entry);
  double old_follower_now = 0, old_follower_after = 0;
  if (old_follower.car != kNone && is_ai(k.at(old_follower.car))) {
    const CarRef o = k.at(old_follower.car);
    old_follower_now = o.speed.acc;
    old_follower_after = idm(o, {old_follower.gap + lenc + old_leader.gap, old_leader.speed});
  }

  int best_target = -1;
  double best_gain = -kInf;
  std::size_t best_index = 0;
  double best_self = 0, best_nf = 0;
  std::uint32_t best_follower = kNone;
  for (const Side side : {Side::left, Side::right}) {
    const int t = side == Side::left ? li.left : li.right;
    if (t < 0) continue;
    const std::size_t at = lower_index(k, t, uc);
    const Leader leader = find_leader(k, me_entry, t, at, uc);
    if (leader.gap < kMinChangeGap) continue;
    const Follower f = find_follower(k, t, at - 1, uc - lenc, me_entry);
    if (f.gap < kMinChangeGap) continue;
    MobilInput in;
    in.self_now = acc_c;
    in.self_after = idm(self, leader);
    in.old_follower_now = old_follower_now;
    in.old_follower_after = old_follower_after;
    if (f.car != kNone) {
      const Leader me{f.gap, vc};
      const CarRef behind = k.at(f.car);
      if (is_ai(behind)) {
        in.new_follower_now = behind.speed.acc;
        in.new_follower_after = idm(behind, me);
      } else {
        // The player (or a released car) behind: only the safety criterion counts, with car parameters.
        const double a = idm_external(behind, me);
        if (a < -p.mobil.b_safe) continue;
      }
    }
    if (!mobil_should_change(p.mobil, in, side)) continue;
    const double gain = mobil_incentive(p.mobil, in) + (side == Side::right ? p.mobil.bias_right : 0.0);
    if (gain > best_gain) {
      best_gain = gain;
      best_target = t;
      best_index = at;
      best_self = in.self_after;
      best_nf = in.new_follower_after;
      best_follower = f.car;
    }
  }
  if (best_target < 0) return false;
  const double s = s_of(n, k.u[c] - 0.5 * k.len[c]);
  k.lat0[c] = li.dir * (centre_t(n, s) - centre_t(best_target, s));
  k.lat[c] = k.lat0[c];
  k.lc_t[c] = 0.0;
  k.from[c] = n;
  k.lane[c] = best_target;
  std::vector<std::uint32_t>& lt = lists[static_cast<std::size_t>(best_target)];
  lt.insert(lt.begin() + static_cast<std::ptrdiff_t>(best_index), me_entry);
  // Both now see the change in this step's integration.
  k.acc[c] = std::min(k.acc[c], best_self);
  if (best_follower != kNone && is_ai(k.at(best_follower))) {
    double& a = k.at(best_follower).speed.acc;
    a = std::min(a, best_nf);
  }
  ++changes;
  return true;
}

void TrafficSim::Impl::lane_change_decisions(double dt) {
  const Direct& k = direct;
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(config.mobil_interval / dt)));
  // This step's share of the cars: the slots c with (steps + c) mod every = 0, in slot order.
  const std::uint64_t first = (every - steps % every) % every;
  for (std::uint64_t slot = first; slot < slots(); slot += every) {
    const auto c = static_cast<std::uint32_t>(slot);
    if (!is_ai(c)) continue;
    const std::uint32_t e = rows.row[c];
    const CarRef o = k.at(e);
    if (o.place.lane < 0 || o.change.t >= 0.0 || o.change.cooldown > 0.0) continue;
    const LaneInfo& li = lanes[static_cast<std::size_t>(o.place.lane)];
    if (li.left < 0 && li.right < 0) continue;
    const std::size_t j = index_in(k, o.place.lane, e, o.offset.u);
    if (j == kNone) continue;
    try_change(c, j);  // true when it started a lane change (counted in lane_changes())
  }
}

void TrafficSim::Impl::integrate(double dt) {
  // Each car's motion depends on its own state alone, so the cars are moved in row order, the order of
  // the arrays. Passing into the next lane appends the car to that lane's list, and the order of a
  // list's entries breaks ties of u in its sort: those passes go in slot order, as they always did.
  passing.clear();
  for (std::uint32_t r = 0; r < rows.count; ++r) {
    Driver& d = rows.driver[r];
    LanePlace& at = rows.place[r];
    LaneSpeed& sp = rows.speed[r];
    double& pos = rows.offset[r].u;
    if (sp.acc == kInf) sp.acc = 0.0;  // accelerations() reached no entry of it
    if ((d.flags & (kAlive | kExternal)) != kAlive || at.lane < 0) continue;
    LaneChange& lc = rows.change[r];
    ballistic_step(pos, sp.v, sp.acc, dt);
    lc.cooldown -= dt;
    if (lc.t >= 0.0) {
      lc.t += dt;
      const double x = lc.t / params[d.type].lane_change_s;
      if (x >= 1.0) {
        lc.lat = 0.0;
        lc.t = -1.0;
        lc.cooldown = kLaneChangeCooldown;
        if (at.from >= 0) {
          mark(at.from);
          at.from = -1;
        }
      } else {
        lc.lat = lc.lat0 * (1.0 - smooth5(x));
      }
    }
    if (pos >= lanes[static_cast<std::size_t>(at.lane)].length) passing.push_back(rows.routes[r].slot);
  }
  std::sort(passing.begin(), passing.end());
  const Direct& k = direct;
  for (const std::uint32_t c : passing) {
    const std::uint32_t e = rows.row[c];
    const CarRef o = k.at(e);
    LanePlace& at = o.place;
    double& pos = o.offset.u;
    while (pos >= lanes[static_cast<std::size_t>(at.lane)].length) {
      const int n = at.lane;
      const int m = route_next(o.route.seed, n);
      if (m < 0) {  // IDM stops before a dead end; this only guards against overshoot
        pos = lanes[static_cast<std::size_t>(n)].length;
        o.speed.v = 0.0;
        break;
      }
      pos -= lanes[static_cast<std::size_t>(n)].length;
      mark(n);
      mark(m);
      lists[static_cast<std::size_t>(m)].push_back(e);
      at.prev_lane = n;
      at.lane = m;
      update_v0(k, c);
      if (at.from >= 0) {
        // The lane being left continues beside the new lane, or the car stops occupying it.
        const int fm = route_next(o.route.seed, at.from);
        mark(at.from);
        const LaneInfo& lm = lanes[static_cast<std::size_t>(m)];
        if (fm >= 0 && (lm.left == fm || lm.right == fm)) {
          at.from = fm;
          mark(fm);
          lists[static_cast<std::size_t>(fm)].push_back(e);
        } else {
          at.from = -1;
        }
      }
    }
  }
}

}  // namespace cw::traffic
