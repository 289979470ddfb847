// The traffic simulation over a road network's lane graph: IDM car following, MOBIL lane changes with a
// smooth lateral move, route choice at junctions, speed limits, lane ends, and external vehicles (the
// player's car and cars handed to physics) that the AI treats as obstacles. traffic_system.hpp runs it
// as a World's system.
//
// Positions. Each car lives on a lane node of road::LaneGraph (road, lane section, lane id). Along it, u
// (m) is the distance of the car's front bumper from where traffic enters the lane: u = s − s0 on right
// lanes (driving with s), u = s1 − s on left lanes (driving against s). u is measured along the reference
// line, so curve radii do not change lane lengths.
//
// Layout. Each car is an entity whose state is five components (car_state.hpp: lane position, speed,
// lane change, vehicle, route), grouped so that the passes over the cars walk contiguous arrays. A CarId is a
// slot plus a generation, so a CarId of a despawned car is detected as stale; a slot maps to its
// entity's row. Each lane keeps the slots on it sorted by u (the per-lane ordering is the simulation's
// own structure, as the dynamic tree is the spatial system's); order barely changes between steps, so
// an insertion sort keeps it sorted in O(n) per step. A car's leader is the next entry of its lane's
// list; for the front car of a lane the search continues into the lanes its route takes next (no O(n²)
// search anywhere).
//
// Lane changes. When MOBIL (mobil.hpp) says change, the car is entered in the target lane's list at once
// and stays in the old lane's list until its lateral move ends: during the move it is a leader (and an
// obstacle) in both lanes, and follows the nearer of its two leaders. The lateral offset from the target
// lane's centre goes from the lane separation to 0 along a quintic smoothstep 1 − (10x³ − 15x⁴ + 6x⁵) over
// the type's lane_change_s, continuous in position, speed and acceleration: never a jump.
//
// Junctions. Where a lane has several successors, a car takes successor number hash(route seed, lane)
// mod count: seeded, deterministic, and the same in a leader search as when the car gets there. Where
// lanes merge (several predecessors), the car nearer the merge point is a virtual leader of the other.
//
// Lane ends. A lane without a driving successor is a dead end: the AI sees a stopped obstacle at its end
// and stops before it, and MOBIL moves it off the ending lane when a neighbour lane allows.
//
// Errors. create() refuses bad parameters and an empty network with a message; spawn() refuses unknown
// lanes, NaN and occupied places; stale ids are refused everywhere. Nothing throws in step().
#pragma once

#include <cstdint>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "clearway/ecs/entity.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/network.hpp"
#include "clearway/traffic/vehicle.hpp"

namespace cw::platform {
class Workers;
}
namespace cw::ecs {
class World;
}

namespace cw::traffic {

struct TrafficConfig {
  std::uint64_t seed = 1;                    // drives desired speeds and route seeds of spawned cars
  double default_speed_limit = 120.0 / 3.6;  // m/s, on every road without its own (OpenDRIVE speed
                                             // records are not read by road/xodr.hpp)
  VehicleParams car = default_params(VehicleType::car);
  VehicleParams van = default_params(VehicleType::van);
  VehicleParams truck = default_params(VehicleType::truck);
  const VehicleParams& params(VehicleType t) const {
    return t == VehicleType::truck ? truck : t == VehicleType::van ? van : car;
  }
  double mobil_interval = 0.25;  // s between two MOBIL decisions of one car (staggered over the cars)
  double lookahead = 300.0;      // m: how far past its lane's end a car searches for a leader
  double stop_margin = 1.0;      // m: where a car stops before a dead end
  double ego_length = 4.6;       // m, the player's car
};

// spawn(): choose the speed that fits the traffic at the place.
inline constexpr double kMatchTraffic = -1.0;

// A handle to a car: slot index plus generation.
struct CarId {
  std::uint32_t index = 0xffffffffu;
  std::uint32_t generation = 0;
  bool valid() const { return index != 0xffffffffu; }
  bool operator==(const CarId&) const = default;
};

struct CarState {
  road::LanePosition position;  // of the front bumper (s on the road)
  double speed = 0;             // m/s
  double acceleration = 0;      // m/s², of the last step
  double lateral = 0;           // m, to the driver's left of the lane centre (non-zero in a lane change)
  int changing_from = 0;        // lane id being left during a lane change, else 0 (the centre lane,
                                // never a driving lane: −1 is the first right lane)
  VehicleType type = VehicleType::car;
  bool external = false;  // released to physics (or the ego): not driven by the AI
  double length = 0;      // m
};

// A world pose (engine frame, +y up) of a car's centre on the road surface.
struct CarPose {
  glm::dvec3 position{0.0};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
};

// Where write_poses() puts one car's pose, e.g. into its entity's scene::Transform.
struct PoseTarget {
  CarId id;
  glm::dvec3* position = nullptr;
  glm::quat* rotation = nullptr;
};

// Below this many cars per thread, write_poses() leaves a thread out: waking one costs more than it saves.
inline constexpr std::size_t kPosesPerThread = 1024;
// Cars per thread from which step() splits its per-car passes (IDM accelerations, integration) over
// the workers it is given: below it one thread does them, since a hand-off costs microseconds.
inline constexpr std::size_t kStepCarsPerThread = 2048;
// MOBIL decisions per thread (a step decides for one car in mobil_interval / dt) from which the step
// makes them on several threads.
inline constexpr std::size_t kDecisionsPerThread = 64;

class TrafficSim {
 public:
  // The network and graph must outlive the simulation and stay unchanged. Each car's state lives in
  // `world`'s component pools (car_state.hpp) on an entity of its own, which the simulation creates when
  // the car is spawned and destroys when it is despawned; the World must outlive the simulation, and
  // holds one simulation at most. Without a World the simulation keeps one of its own. Fails with
  // bad_value on bad parameters, a network without driving lanes or a World already in use, and as
  // World::group does when another group owns one of the cars' components.
  static Result<std::unique_ptr<TrafficSim>> create(const road::RoadNetwork& net,
                                                    const road::LaneGraph& graph,
                                                    const TrafficConfig& config);
  static Result<std::unique_ptr<TrafficSim>> create(const road::RoadNetwork& net,
                                                    const road::LaneGraph& graph, const TrafficConfig& config,
                                                    ecs::World& world);
  ~TrafficSim();
  TrafficSim(const TrafficSim&) = delete;
  TrafficSim& operator=(const TrafficSim&) = delete;

  // ---- cars --------------------------------------------------------------------------------------
  // A new AI car with its front bumper at `at` (a driving lane) and speed (m/s), or with speed
  // kMatchTraffic the larger of its desired speed and the follower's speed, capped by the IDM
  // equilibrium speed for the gap ahead and by the leader's speed plus what braking at b closes; then a
  // place where the car behind would brake harder than b_safe is refused.
  // Fails with bad_value for an unknown or non-driving lane, a non-finite or negative speed, or a place
  // that overlaps another car in that lane (a bumper gap below `min_gap` m); with entity_limit when the
  // World has no room for the car's entity.
  Result<CarId> spawn(const road::LanePosition& at, VehicleType type, double speed, double min_gap = 0.5);
  bool despawn(CarId id);
  bool alive(CarId id) const;
  // The car's entity, which carries its state; null for a stale id.
  ecs::Entity entity(CarId id) const;
  ecs::World& world() const;
  // Called with a despawned car's entity just before the simulation destroys it.
  void on_destroy(std::function<void(ecs::Entity)> hook);
  std::size_t car_count() const;  // AI and released cars, not the ego
  // The live cars (not the ego), in slot order.
  void cars(std::vector<CarId>& out) const;
  bool state(CarId id, CarState& out) const;
  // Pose of the car's centre: lane centre plus lateral offset, heading from the road plus the yaw of the
  // lateral move, pitch from the elevation profile. False for a stale id or a car off the lanes.
  bool pose(CarId id, CarPose& out) const;
  // pose() of many cars, each written through its target's pointers (a stale id or a car off the lanes
  // leaves its target as it was). With `workers` the targets are split over its threads once there are
  // kPosesPerThread of them per thread; each pose depends on its own car alone, so the bits are the
  // same on any number of threads.
  void write_poses(std::span<const PoseTarget> targets, platform::Workers* workers = nullptr) const;

  // ---- the player's car --------------------------------------------------------------------------
  // Where the player's car is this step (front bumper) and how fast it goes; AI cars in its lane treat it
  // as leader or follower. A position off the driving lanes clears it, and false; false too when the
  // World has no room for the ego's entity. The ego is never moved here.
  bool set_ego(const road::LanePosition& at, double speed);
  // The entity to carry the ego's state (the player's car), instead of a new one; before the first
  // set_ego(). False when `e` is not a live entity without traffic state, or when the ego exists already
  // on another entity (true when it is on `e`).
  bool set_ego_entity(ecs::Entity e);
  void clear_ego();

  // ---- hand-over to physics ----------------------------------------------------------------------
  // release(): the AI stops driving the car (for full physics after a contact). It stays an obstacle at
  // the place last given by set_external(), or where it was released; set_external() with a road of −1
  // takes it out of the lane lists (off the road). reclaim(): the AI drives it again from the place and
  // speed last given, and false (the car stays released) while that place is off the driving lanes or
  // within 0.5 m of another car in its lane.
  bool release(CarId id);
  bool set_external(CarId id, const road::LanePosition& at, double speed);
  bool reclaim(CarId id);

  // ---- speed limits ------------------------------------------------------------------------------
  // m/s for one road (index into RoadNetwork::roads); false for an unknown road or a non-positive value.
  bool set_speed_limit(int road, double speed);
  double speed_limit(int road) const;

  // ---- stepping ----------------------------------------------------------------------------------
  // One step of dt s (the game's fixed step, 1/120 s): accelerations, MOBIL, integration, lane lists.
  // With `workers`, the accelerations and the integration, in which each car's result depends on the
  // others' state from before the pass alone, are split over its threads once there are
  // kStepCarsPerThread cars per thread, and the MOBIL decisions once there are kDecisionsPerThread of
  // them per thread (each made on the state before the step's lane changes, and made again on one thread
  // where a change before it in slot order touched what it read); the bits are the same on any number
  // of threads.
  void step(double dt, platform::Workers* workers = nullptr);

  // ---- checks ------------------------------------------------------------------------------------
  // AI–AI pairs (the ego and released cars excluded) whose bumper gap is below 0 in the same lane,
  // including the lanes a lane-changing car occupies, and across a lane's end into the lane its front car
  // drives into.
  std::size_t count_collisions() const;
  // True if any live car has a non-finite position, speed, acceleration or lateral offset.
  bool has_nan() const;
  // A hash of every live car's slot, lane, u, speed and lateral offset, for determinism tests.
  std::uint64_t state_hash() const;
  // Number of live cars whose lane list entry is in this lane node (including lane-changing ones).
  std::size_t cars_on_lane(int node) const;

  // ---- queries for an outside driver (the autopilot, a scripted driver) ---------------------------
  // The nearest car (AI or released, not the ego) ahead of a point on a road, found through the lane
  // lists of `at.road`'s lanes with id `at.lane` (every section), so the cost is the cars in that lane,
  // not all cars. A car counts when it is on that road and in that lane, or leaving it in a lane change.
  // "Ahead" is along the direction of travel (right lanes, id < 0, run with s) by more than `half_length`
  // (the asker's centre to its front bumper, m), the rule traffic applies to the ego, so two overlapping
  // cars never both wait for each other. Sets `gap` (m, bumper to bumper: the car's rear to the asker's
  // front) and `speed` (m/s) when that gap is below `gap`; returns whether it did.
  bool nearest_ahead(const road::LanePosition& at, double half_length, double& gap, double& speed) const;
  std::uint64_t lane_changes() const;  // lane changes started since creation

  const road::RoadNetwork& network() const;
  const road::LaneGraph& graph() const;
  const TrafficConfig& config() const;
  // Length (m) of a lane node along the reference line, 0 for an unknown node.
  double lane_length(int node) const;
  bool is_driving(int node) const;
  // The lane node and u of a lane position, false when it is no driving lane.
  bool locate(const road::LanePosition& at, int& node, double& u) const;
  road::LanePosition position_of(int node, double u) const;

 private:
  struct Impl;
  explicit TrafficSim(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::traffic
