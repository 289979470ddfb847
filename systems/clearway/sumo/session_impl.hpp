// The exchange both sessions (session.hpp) make, over an API given as a type: TraciApi (libtraci) in
// link.cpp, LibsumoApi (libsumo) in libsumo_session.cpp. The two libraries have the same functions in
// different namespaces and cannot be included in one file, so each includer includes its own SUMO header
// first and instantiates ApiSession with it; start() is defined by each.
//
// What one step reads: each vehicle's position, angle and speed, its type (class and length, asked once
// per type) and its slope, from the context subscription around the ego. How they come depends on what
// a value costs where SUMO runs (Api::kValuesOnce):
//   - Over TraCI all five ride on the subscription. A value costs the server little (about 0.05 ms for
//     300 vehicles), and a question of its own costs a round trip, which a burst of new vehicles (all of
//     them, at the first answer) would multiply.
//   - In process a value costs libsumo about 0.3 ms per 375 vehicles (its generic variable handler makes
//     one lookup and one allocation per vehicle and value, and hands the lot over as a copied map), while
//     a question is a function call. So the subscription carries three values, and a vehicle's type and
//     slope are asked once, when it first appears; after that its pitch follows from its last two
//     positions (the chord's slope over one SUMO step), held while it moves under kMinPitchRun m in a step.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "clearway/sumo/session.hpp"

namespace cw::sumo::detail {

inline constexpr double kMinPitchRun = 0.2;  // m of horizontal travel in one SUMO step

template <class T>
const T* result_as(const libsumo::TraCIResults& r, int var) {
  const auto it = r.find(var);
  return it == r.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
}

template <class Api>
class ApiSession final : public Session {
 public:
  double start(const LinkOptions& options) override;  // each includer defines it

  void exchange(const EgoSample& ego, Snapshot& snap) override {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    bool added_now = false;
    if (ego.valid) {
      if (in_sumo_) {
        try {
          Api::Vehicle::moveToXY(opt_.ego_id, "", -1, ego.x, ego.y, ego.angle_deg, 2);
        } catch (const libsumo::TraCIException&) {
          in_sumo_ = false;  // SUMO let it arrive or someone removed it: it enters again
        }
      }
      if (!in_sumo_) {
        add_ego();
        Api::Vehicle::moveToXY(opt_.ego_id, "", -1, ego.x, ego.y, ego.angle_deg, 2);
        in_sumo_ = added_now = true;
      }
      // No setSpeed: SUMO takes the distance moveToXY moved it over one step as its speed, which is the
      // speed it drove (and a round trip fewer).
    }
    const auto t_step = Clock::now();
    Api::Simulation::step();
    const auto t_stepped = Clock::now();
    snap.write_ms = std::chrono::duration<double, std::milli>(t_step - t0).count();
    snap.step_ms = std::chrono::duration<double, std::milli>(t_stepped - t_step).count();
    std::vector<std::string> removed;
    if (opt_.measure_context && in_sumo_ && !added_now) {
      // Benchmarks: the context's cost on its own. The subscription was dropped after the previous
      // answer, so this step carried none; subscribing again computes and sends this step's context at
      // once. One round trip more than the step's answer carries it in, timed too.
      const auto s0 = Clock::now();
      Api::Vehicle::subscribeContext(opt_.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt_.radius_m, vars_);
      const auto s1 = Clock::now();
      [[maybe_unused]] const double now = Api::Simulation::getTime();  // a plain round trip
      const auto s2 = Clock::now();
      snap.context_ms = std::chrono::duration<double, std::milli>(s1 - s0).count();
      snap.round_trip_ms = std::chrono::duration<double, std::milli>(s2 - s1).count();
    }
    if (added_now) {
      // The subscription's answer carries the values of this step, so no further step is needed.
      Api::Vehicle::subscribeContext(opt_.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt_.radius_m, vars_);
      if (!cleared_ && opt_.clear_m > 0.0) clear_room(removed);
      cleared_ = true;
    }
    const libsumo::TraCIResults sim = Api::Simulation::getSubscriptionResults("");
    if (const auto* t = result_as<libsumo::TraCIDouble>(sim, libsumo::VAR_TIME)) snap.time = t->value;
    if (const auto* n = result_as<libsumo::TraCIInt>(sim, libsumo::VAR_MIN_EXPECTED_VEHICLES))
      snap.total = static_cast<std::size_t>(std::max(0, n->value));
    ++epoch_;
    if (in_sumo_) read_context(removed, snap);
    if constexpr (Api::kValuesOnce) {  // forget the vehicles this answer left out
      for (auto it = known_.begin(); it != known_.end();)
        it = it->second.epoch == epoch_ ? std::next(it) : known_.erase(it);
    }
    const auto t1 = Clock::now();
    snap.exchange_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    snap.read_ms =
        std::max(0.0, snap.exchange_ms - snap.write_ms - snap.step_ms - snap.context_ms - snap.round_trip_ms);
    if (opt_.measure_context && in_sumo_)
      Api::Vehicle::unsubscribeContext(opt_.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt_.radius_m);
  }

  void close() noexcept override {
    if (!started_) return;
    started_ = false;
    try {
      Api::Simulation::close();
    } catch (const std::exception&) {
      // A server already gone: nothing to close.
    }
  }

 private:
  struct TypeInfo {
    std::string vclass;
    double length = 4.6;
  };
  struct Known {  // in process: a vehicle seen in the previous answer
    const TypeInfo* type = nullptr;
    double x = 0, y = 0, z = 0, slope_deg = 0;
    std::uint64_t epoch = 0;
  };

  // Puts the ego into SUMO as a vehicle of its own type ("<ego>_type": a passenger car of its length) on
  // a one-edge route; moveToXY with keepRoute 2 then places it wherever it is. SUMO neither steers it
  // nor changes its speed or lane (speed and lane-change modes 0).
  void add_ego() {
    const std::string route = opt_.ego_id + "_route", type = opt_.ego_id + "_type";
    if (!ego_type_ready_) {
      std::string edge;
      for (const std::string& e : Api::Edge::getIDList())
        if (!e.empty() && e[0] != ':') {
          edge = e;
          break;
        }
      Api::Route::add(route, {edge});
      Api::VehicleType::copy("DEFAULT_VEHTYPE", type);
      Api::VehicleType::setLength(type, opt_.ego_length);
      Api::VehicleType::setVehicleClass(type, "passenger");
      ego_type_ready_ = true;
    }
    Api::Vehicle::add(opt_.ego_id, route, type, "now");
    Api::Vehicle::setSpeedMode(opt_.ego_id, 0);
    Api::Vehicle::setLaneChangeMode(opt_.ego_id, 0);
  }

  // Room for the ego where it first appears: SUMO placed its own vehicles without knowing of it, so those
  // in its lane within clear_m of it go (as the embedded traffic clears the player's lane). Other
  // drivers' cars (clearway_K) are people: they stay.
  void clear_room(std::vector<std::string>& removed) {
    const std::string lane = Api::Vehicle::getLaneID(opt_.ego_id);
    if (lane.empty()) return;  // placed off the lanes: no lane to clear (and libsumo has no lane position)
    const double at = Api::Vehicle::getLanePosition(opt_.ego_id);
    for (const auto& [id, r] : Api::Vehicle::getContextSubscriptionResults(opt_.ego_id)) {
      if (id.starts_with("clearway_") || Api::Vehicle::getLaneID(id) != lane) continue;
      if (std::abs(Api::Vehicle::getLanePosition(id) - at) < opt_.clear_m) {
        Api::Vehicle::remove(id);
        removed.push_back(id);
      }
    }
  }

  const TypeInfo& type_info(const std::string& type) {
    auto it = types_.find(type);
    if (it == types_.end())
      it = types_
               .emplace(type,
                        TypeInfo{Api::VehicleType::getVehicleClass(type), Api::VehicleType::getLength(type)})
               .first;
    return it->second;  // std::map: the reference stays valid as types are added
  }

  void read_context(const std::vector<std::string>& removed, Snapshot& snap) {
    const libsumo::SubscriptionResults around = Api::Vehicle::getContextSubscriptionResults(opt_.ego_id);
    snap.vehicles.reserve(around.size());
    for (const auto& [id, r] : around) {  // a std::map: sorted by id
      if (id == opt_.ego_id || std::find(removed.begin(), removed.end(), id) != removed.end()) continue;
      VehicleSample v;
      v.id = id;
      if (const auto* p = result_as<libsumo::TraCIPosition>(r, libsumo::VAR_POSITION3D)) {
        v.x = p->x;
        v.y = p->y;
        v.z = p->z;
      }
      if (const auto* a = result_as<libsumo::TraCIDouble>(r, libsumo::VAR_ANGLE)) v.angle_deg = a->value;
      if (const auto* s = result_as<libsumo::TraCIDouble>(r, libsumo::VAR_SPEED)) v.speed = s->value;
      if constexpr (!Api::kValuesOnce) {
        if (const auto* s = result_as<libsumo::TraCIDouble>(r, libsumo::VAR_SLOPE)) v.slope_deg = s->value;
        if (const auto* t = result_as<libsumo::TraCIString>(r, libsumo::VAR_TYPE)) {
          const TypeInfo& type = type_info(t->value);
          v.vclass = type.vclass;
          v.length = type.length;
        }
        snap.vehicles.push_back(std::move(v));
        continue;
      }
      auto [it, first] = known_.try_emplace(id);
      Known& k = it->second;
      if (first) {
        k.type = &type_info(Api::Vehicle::getTypeID(id));
        k.slope_deg = Api::Vehicle::getSlope(id);
      } else {
        const double run = std::hypot(v.x - k.x, v.y - k.y);
        if (run > kMinPitchRun) k.slope_deg = std::atan2(v.z - k.z, run) * (180.0 / std::numbers::pi);
      }
      k.x = v.x;
      k.y = v.y;
      k.z = v.z;
      k.epoch = epoch_;
      v.slope_deg = k.slope_deg;
      v.vclass = k.type->vclass;
      v.length = k.type->length;
      snap.vehicles.push_back(std::move(v));
    }
  }

  LinkOptions opt_;
  const std::vector<int> vars_ =
      Api::kValuesOnce ? std::vector<int>{libsumo::VAR_POSITION3D, libsumo::VAR_ANGLE, libsumo::VAR_SPEED}
                       : std::vector<int>{libsumo::VAR_POSITION3D, libsumo::VAR_ANGLE, libsumo::VAR_SLOPE,
                                          libsumo::VAR_SPEED, libsumo::VAR_TYPE};
  bool started_ = false, in_sumo_ = false, ego_type_ready_ = false, cleared_ = false;
  std::map<std::string, TypeInfo> types_;
  std::unordered_map<std::string, Known> known_;
  std::uint64_t epoch_ = 0;
};

}  // namespace cw::sumo::detail
