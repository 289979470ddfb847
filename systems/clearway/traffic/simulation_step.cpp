// One step of the traffic simulation (simulation.hpp): IDM accelerations from each car's leader (Treiber
// et al. 2000), MOBIL lane-change decisions (Kesting et al. 2007) staggered over the cars, and the
// integration of speed, position and the lateral move, with cars passing into the next lane of their route.
#include "clearway/traffic/sim_state.hpp"

#include "clearway/platform/workers.hpp"

namespace cw::traffic {

namespace {

// A pass over n items split over the workers: job(begin, end) for chunks of
// platform::Workers::chunk_for(kStepCarsPerThread) items, or once for all of them. Each chunk's results
// stand at its own items' places in flat buffers, with its counts at ChunkCounts[begin / chunk], so the
// inner loops make no call (that would make the compiler re-read every array pointer after it).
constexpr std::size_t kStepChunk = platform::Workers::chunk_for(kStepCarsPerThread);

std::size_t chunks_of(std::size_t n) {
  return std::max<std::size_t>(1, (n + kStepChunk - 1) / kStepChunk);
}

void run_split(platform::Workers* workers, std::size_t n,
               const std::function<void(std::size_t, std::size_t)>& job) {
  if (workers)
    workers->run(n, kStepCarsPerThread, job);
  else if (n > 0)
    job(0, n);
}

}  // namespace

void TrafficSim::Impl::sort_lists(platform::Workers* workers) {
  // Each list is sorted on its own, so the lists can go to different threads: by list, once the step
  // splits its other passes.
  // The rows stand for the entries (one per car, two during a lane change): enough to choose the split,
  // which cannot change the bits.
  const bool split = workers && workers->threads_for(rows.count, kStepCarsPerThread) > 1;
  auto job = [this](std::size_t begin, std::size_t end) {
    for (std::size_t n = begin; n < end; ++n) sort_list(lists[n]);
  };
  if (split)
    workers->run(lists.size(), 1, job);
  else
    job(0, lists.size());
}

void TrafficSim::Impl::accelerations(platform::Workers* workers) {
  // Every car with an entity, in row order (a slot without one is never read for its acceleration), on
  // the threads that move the same rows in integrate(), whose caches hold them.
  run_split(workers, rows.count, [this](std::size_t begin, std::size_t end) {
    LaneSpeed* const speed = rows.speed;
    for (std::size_t r = begin; r < end; ++r) speed[r].acc = kInf;
  });
  // A car's acceleration is the least of the IDM accelerations behind its leader in each list it stands
  // in: its lane's, and during a lane change the lane it leaves. Each entry's value reads only positions
  // and speeds, which this pass does not write, so the entries are split over the threads. The entry in
  // the car's own lane writes its acceleration (one writer per car, as fix_lists() left each car in a
  // list once); the one in the lane it leaves is kept in its chunk's `second` and taken after the pass.
  // The least of two values is the same bits in either order: IDM never gives −0 or NaN here, and a NaN
  // would lose both ways.
  list_start.resize(lists.size() + 1);
  std::size_t total = 0;
  for (std::size_t n = 0; n < lists.size(); ++n) {
    list_start[n] = total;
    total += lists[n].size();
  }
  list_start[lists.size()] = total;
  const std::size_t chunks = chunks_of(total);
  split_counts.assign(chunks, {});
  if (second_buf.size() < total) second_buf.resize(total);
  if (lane_index.size() < rows.count) lane_index.resize(rows.count);
  run_split(workers, total, [this](std::size_t begin, std::size_t end) {
    const Direct k = direct;
    std::pair<std::uint32_t, double>* const second = second_buf.data() + begin;
    std::size_t seconds = 0;
    // The last list starting at or before `begin` (empty lists share their start with the next one).
    auto n = static_cast<std::size_t>(std::upper_bound(list_start.begin(), list_start.end(), begin) -
                                      list_start.begin()) -
             1;
    for (; n < lists.size() && list_start[n] < end; ++n) {
      const std::vector<std::uint32_t>& ln = lists[n];
      const std::size_t j_end = std::min(end, list_start[n + 1]) - list_start[n];
      for (std::size_t j = begin > list_start[n] ? begin - list_start[n] : 0; j < j_end; ++j) {
        const std::uint32_t e = ln[j];  // a row: fix_lists() left no ghost entry
        const CarRef o = k.at(e);
        if (o.driver.flags & kExternal) continue;
        const Leader l = find_leader(k, e, static_cast<int>(n), j + 1, o.offset.u);
        LaneSpeed& sp = o.speed;
        const double a = idm_acceleration(params[o.driver.type].idm, sp.v0, sp.v, l.gap, sp.v - l.speed,
                                          idm_root[o.driver.type]);
        if (o.place.lane == static_cast<int>(n)) {
          if (a < sp.acc) sp.acc = a;
          lane_index[e] = static_cast<std::uint32_t>(j);
        } else {
          second[seconds++] = {e, a};
        }
      }
    }
    split_counts[begin / kStepChunk].seconds = seconds;
  });
  for (std::size_t i = 0; i < chunks; ++i) {
    const std::pair<std::uint32_t, double>* second = second_buf.data() + i * kStepChunk;
    for (std::size_t q = 0; q < split_counts[i].seconds; ++q) {
      double& a = rows.speed[second[q].first].acc;
      if (second[q].second < a) a = second[q].second;
    }
  }
  // A car no list entry reached (external, or on no lane) gets 0: integrate() sets it, in its own walk
  // over the rows.
}

void TrafficSim::Impl::plan_change(std::uint32_t c, std::size_t j, ChangePlan& plan) const {
  const Direct& k = direct;
  const std::uint32_t me_entry = rows.row[c];
  const CarRef self = k.at(me_entry);
  const double uc = self.offset.u, lenc = self.driver.length, vc = self.speed.v, acc_c = self.speed.acc;
  const int n = self.place.lane;
  const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
  const VehicleParams& p = par(k, c);
  plan.target = -1;
  // The move must end in this lane section, where the two lanes run side by side, except off a lane
  // that ends here: there the car leaves the ending lane behind as it crosses into the next section.
  if (!li.next.empty() && li.length - uc < vc * p.lane_change_s + 10.0) return;
  if (uc < lenc) return;  // the rear is still in the lane before
  plan.lanes[0] = n;
  plan.lanes[1] = li.left;
  plan.lanes[2] = li.right;
  for (ListRead& r : plan.read) r.saw(uc);
  plan.acc_of[0] = me_entry;

  const Leader old_leader = find_leader(k, me_entry, n, j + 1, uc, &plan.read[0]);
  const Follower old_follower = find_follower(k, n, j - 1, uc - lenc, me_entry, &plan.read[0]);
  double old_follower_now = 0, old_follower_after = 0;
  if (old_follower.car != kNone && is_ai(k.at(old_follower.car))) {
    const CarRef o = k.at(old_follower.car);
    old_follower_now = o.speed.acc;
    plan.acc_of[1] = old_follower.car;
    old_follower_after = idm(o, {old_follower.gap + lenc + old_leader.gap, old_leader.speed});
  }

  double best_gain = -kInf;
  for (const Side side : {Side::left, Side::right}) {
    const int t = side == Side::left ? li.left : li.right;
    if (t < 0) continue;
    ListRead& read = plan.read[side == Side::left ? 1 : 2];
    // From where the car's last decision looked in this list, when that entry is still in it where
    // accelerations() saw it: cars beside one another keep their order for a while.
    const std::vector<std::uint32_t>& lt = lists[static_cast<std::size_t>(t)];
    std::vector<std::uint32_t>& hint = side_hint[side == Side::left ? 0 : 1];
    std::size_t at;
    // Both the hints and lane_index are sized to the rows before the decisions (accelerations(),
    // lane_change_decisions()).
    const std::uint32_t h = hint[me_entry];
    if (h < rows.count && lane_index[h] < lt.size() && lt[lane_index[h]] == h)
      at = lower_index_from(k, t, uc, lane_index[h]);
    else
      at = lower_index(k, t, uc);
    if (!lt.empty()) hint[me_entry] = lt[std::min(at, lt.size() - 1)];
    const Leader leader = find_leader(k, me_entry, t, at, uc, &read);
    if (leader.gap < kMinChangeGap) continue;
    const Follower f = find_follower(k, t, at - 1, uc - lenc, me_entry, &read);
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
        plan.acc_of[side == Side::left ? 2 : 3] = f.car;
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
      plan.target = t;
      plan.index = at;
      plan.self_after = in.self_after;
      plan.follower_after = in.new_follower_after;
      plan.follower = f.car;
    }
  }
}

void TrafficSim::Impl::commit_change(std::uint32_t c, const ChangePlan& plan) {
  const Direct& k = direct;
  const int n = k.lane[c];
  const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
  const double s = s_of(n, k.u[c] - 0.5 * k.len[c]);
  k.lat0[c] = li.dir * (centre_t(n, s) - centre_t(plan.target, s));
  k.lat[c] = k.lat0[c];
  k.lc_t[c] = 0.0;
  k.from[c] = n;
  k.lane[c] = plan.target;
  std::vector<std::uint32_t>& lt = lists[static_cast<std::size_t>(plan.target)];
  lt.insert(lt.begin() + static_cast<std::ptrdiff_t>(plan.index), rows.row[c]);
  // Both now see the change in this step's integration.
  k.acc[c] = std::min(k.acc[c], plan.self_after);
  if (plan.follower != kNone && is_ai(k.at(plan.follower))) {
    double& a = k.at(plan.follower).speed.acc;
    a = std::min(a, plan.follower_after);
  }
  ++changes;
}

void TrafficSim::Impl::lane_change_decisions(double dt, platform::Workers* workers) {
  const Direct& k = direct;
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(config.mobil_interval / dt)));
  // This step's share of the cars: the slots c with (steps + c) mod every = 0, in slot order, each
  // deciding on the state the ones before it left.
  const std::uint64_t first = (every - steps % every) % every;
  candidates.clear();
  for (std::uint64_t slot = first; slot < slots(); slot += every) {
    const auto c = static_cast<std::uint32_t>(slot);
    if (!is_ai(c)) continue;
    const std::uint32_t e = rows.row[c];
    const CarRef o = k.at(e);
    if (o.place.lane < 0 || o.change.t >= 0.0 || o.change.cooldown > 0.0) continue;
    const LaneInfo& li = lanes[static_cast<std::size_t>(o.place.lane)];
    if (li.left < 0 && li.right < 0) continue;
    candidates.push_back({c, e});
  }
  for (std::vector<std::uint32_t>& hint : side_hint)
    if (hint.size() < rows.count) hint.resize(rows.count, kNone);
  // On several threads every decision is made at once, on the state before any of them, and then taken
  // in slot order. A decision stands when no change taken before it in this step inserted into a list
  // within what it read, or lowered an acceleration it read (most steps take no change or one, and most
  // decisions are to stay); else it is made again, on the state the changes before it left, as one
  // thread makes every decision.
  const bool split = workers && workers->threads_for(candidates.size(), kDecisionsPerThread) > 1;
  if (split) {
    plans.resize(candidates.size());
    workers->run(candidates.size(), kDecisionsPerThread, [this](std::size_t begin, std::size_t end) {
      const Direct& kk = direct;
      for (std::size_t i = begin; i < end; ++i) {
        const Candidate& d = candidates[i];
        const CarRef o = kk.at(d.entry);
        const std::size_t j = own_index(kk, o.place.lane, d.entry, o.offset.u);
        plans[i] = ChangePlan{};
        if (j != kNone) plan_change(d.slot, j, plans[i]);
      }
    });
  }
  inserted.clear();
  lowered.clear();
  auto stands = [&](const ChangePlan& plan) {
    for (const auto& [t, at] : inserted)
      for (int i = 0; i < 3; ++i)
        if (plan.lanes[i] >= 0 &&
            (plan.read[i].far || (plan.lanes[i] == t && plan.read[i].lo <= at && at <= plan.read[i].hi)))
          return false;
    for (const std::uint32_t e : plan.acc_of)
      if (e != kNone && std::find(lowered.begin(), lowered.end(), e) != lowered.end()) return false;
    return true;
  };
  ChangePlan fresh;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& d = candidates[i];
    const CarRef o = k.at(d.entry);
    const bool standing = split && stands(plans[i]);
    ChangePlan& plan = standing ? plans[i] : fresh;
    if (!standing) {
      plan = ChangePlan{};
      const std::size_t j = own_index(k, o.place.lane, d.entry, o.offset.u);
      if (j != kNone) plan_change(d.slot, j, plan);
    }
    if (plan.target < 0) continue;
    // A standing change goes in where the list, as the changes before it left it, puts it: a few places
    // from where it was planned.
    if (standing)
      for (const auto& [t, at] : inserted)
        if (t == plan.target) {
          plan.index = lower_index_from(k, t, o.offset.u, plan.index);
          break;
        }
    // What later planned decisions are checked against (stands()); plans are only made ahead when split.
    if (split) {
      inserted.emplace_back(plan.target, o.offset.u);
      lowered.push_back(d.entry);
      if (plan.follower != kNone) lowered.push_back(plan.follower);
    }
    commit_change(d.slot, plan);  // counted in lane_changes()
  }
}

void TrafficSim::Impl::integrate(double dt, platform::Workers* workers) {
  // Each car's motion depends on its own state alone, so the rows are split over the threads. What a
  // row changes beyond its own state, the lanes a finished change leaves and a pass into the next lane,
  // is kept per chunk and done after, in row order. Passing into the next lane appends the car to that
  // lane's list, and the order of a list's entries breaks ties of u in its sort: those passes go in slot
  // order, as they always did.
  const std::size_t chunks = chunks_of(rows.count);
  split_counts.assign(chunks, {});
  if (ended_buf.size() < rows.count) ended_buf.resize(rows.count);
  if (passing_buf.size() < rows.count) passing_buf.resize(rows.count);
  run_split(workers, rows.count, [this, dt](std::size_t begin, std::size_t end) {
    const Rows& w = rows;
    int* const ended = ended_buf.data() + begin;
    std::uint32_t* const pass = passing_buf.data() + begin;
    std::size_t n_ended = 0, n_pass = 0;
    for (auto r = static_cast<std::uint32_t>(begin); r < end; ++r) {
      Driver& d = w.driver[r];
      LanePlace& at = w.place[r];
      LaneSpeed& sp = w.speed[r];
      double& pos = w.offset[r].u;
      if (sp.acc == kInf) sp.acc = 0.0;  // accelerations() reached no entry of it
      if ((d.flags & (kAlive | kExternal)) != kAlive || at.lane < 0) continue;
      LaneChange& lc = w.change[r];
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
            ended[n_ended++] = at.from;
            at.from = -1;
          }
        } else {
          lc.lat = lc.lat0 * (1.0 - smooth5(x));
        }
      }
      if (pos >= lanes[static_cast<std::size_t>(at.lane)].length) pass[n_pass++] = w.routes[r].slot;
    }
    split_counts[begin / kStepChunk] = {0, n_ended, n_pass};
  });
  passing.clear();
  for (std::size_t i = 0; i < chunks; ++i) {
    const std::size_t at = i * kStepChunk;
    for (std::size_t q = 0; q < split_counts[i].ended; ++q) mark(ended_buf[at + q]);
    passing.insert(passing.end(), passing_buf.begin() + static_cast<std::ptrdiff_t>(at),
                   passing_buf.begin() + static_cast<std::ptrdiff_t>(at + split_counts[i].passing));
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
