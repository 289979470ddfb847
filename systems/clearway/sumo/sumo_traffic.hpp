// SUMO as the traffic of a World: the cars SUMO (a server, or libsumo in this process) simulates around
// the ego become entities with a scene::Transform and a SumoCar, made and removed through the same spawn
// hooks as the embedded traffic (traffic_system.hpp), so the dynamic tree, the culling and the renderer
// treat them alike.
//
// Time. SUMO steps at its own step length (0.1 s by default); the World steps at the game's fixed step
// (1/120 s). Every n = step_length / dt World steps is an exchange boundary: there the answer of the
// exchange started at the previous boundary is applied, and the next exchange (the ego's pose, one SUMO
// step, the vehicles within the radius) is handed to the link's worker thread, which runs it while the
// next n steps render. Between boundaries each car's pose is interpolated between SUMO's last two
// answers, so SUMO's cars are drawn one SUMO step (0.1 s) late and move smoothly. What is applied depends
// only on the step count, never on thread timing: a drive with the same seed is the same drive.
//
// Frames. SUMO reports a vehicle's front bumper in its network frame, which is the OpenDRIVE inertial
// frame shifted by the net file's <location netOffset>. A car's Transform is its centre, half its
// length behind the bumper, on the engine frame (road::to_engine), with heading from SUMO's angle
// (clockwise from north) and pitch from its slope.
//
// Failure. When the server dies or stops answering, failure() says which address and what happened,
// and SUMO's cars stay frozen where they last were (still drawn, still obstacles); nothing waits longer
// than the link's answer timeout (1 s; in process, where no server can be lost, a slow step is waited
// for up to SumoOptions::in_process_timeout_s).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/sumo/link.hpp"
#include "clearway/sumo/server.hpp"
#include "clearway/traffic/backend.hpp"
#include "clearway/traffic/vehicle.hpp"

namespace cw::sumo {

// SUMO network = OpenDRIVE inertial + offset (m).
struct NetOffset {
  double x = 0, y = 0;
};
// The netOffset of a .net.xml file. Errc::bad_file (unreadable) or bad_format (no netOffset of two numbers),
// with a message naming the file.
Status read_net_offset(const std::string& net_path, NetOffset& out);
// The net file a .sumocfg names (<net-file value=…>, relative to the configuration's folder); errors as
// read_net_offset's.
Status read_config_net(const std::string& config_path, std::string& net_path);

// SUMO's vehicle class → Clearway's model: trucks, trailers, buses and coaches draw as trucks,
// "delivery" as vans, everything else as cars.
traffic::VehicleType vehicle_type_of(const std::string& vclass);

struct SumoOptions {
  std::string config;   // a .sumocfg: started locally unless `address` is set; names the net either way
  std::string address;  // "sumo://HOST:PORT": a running server (one client of num_clients)
  int num_clients = 1;  // a local server waits for this many clients
  int order = 1;        // this client's order (1..num_clients)
  std::uint64_t seed = 1;
  double radius_m = 600.0;        // the context subscription around the ego
  double answer_timeout_s = 1.0;  // longest wait for one exchange
  // With num_clients > 1 SUMO answers a step when every driver has asked for it, so an answer also waits
  // for the slowest driver (one still loading, or behind on a loaded machine): the wait is this long. A
  // server that dies is still reported at once (its connection closes).
  double peers_timeout_s = 5.0;
  double ego_length = 4.6;        // m
  std::string log_path;           // the local server's log (empty: in the temporary folder)
  double wait_for_drivers_s = 120.0;  // with num_clients > 1: how long the first answer may take
  // SUMO in this process (libsumo) on `config`, with no server and no other clients. Its step is waited
  // for up to in_process_timeout_s: a slow step in process is a slow step, not a lost server.
  bool in_process = false;
  double in_process_timeout_s = 60.0;
};

// Every SUMO car entity has one.
struct SumoCar {
  std::uint32_t key = 0;  // index into SumoTraffic's table of SUMO ids
  traffic::VehicleType type = traffic::VehicleType::car;
};

// The SUMO traffic back end (traffic/backend.hpp).
class SumoTraffic final : public traffic::TrafficBackend {
 public:

  using Notice = std::function<void(const std::string&)>;
  // Starts the local server (or reaches `address`) and connects. Fails with bad_value on bad options,
  // bad_file or bad_format for a configuration or net file that does not read, unavailable when SUMO does
  // not start or cannot be reached. `notice` hears what the user should know while it waits (a server
  // waiting for the other drivers).
  static Result<std::unique_ptr<SumoTraffic>> create(const SumoOptions& options, Notice notice = {});
  ~SumoTraffic() override;

  const char* name() const override { return "sumo"; }
  std::string describe() const override;
  void on_spawn(SpawnHook hook) override { on_spawn_ = std::move(hook); }
  void on_despawn(DespawnHook hook) override { on_despawn_ = std::move(hook); }
  ecs::Status add_system(ecs::World& world) override;

  // The ego car: its entity's Transform (centre, engine frame) is written into SUMO at each boundary;
  // SUMO takes the distance it moved as its speed.
  void follow(ecs::Entity ego) override { ego_ = ego; }

  // One World step of dt s.
  void step(ecs::World& world, double dt);

  bool failed() const { return !failure_.empty(); }
  std::string failure() const override { return failure_; }
  std::size_t car_count() const { return cars_.size(); }
  const Snapshot& last() const { return last_; }  // the latest applied answer
  double step_length() const;
  int steps_per_exchange() const { return per_exchange_; }
  const NetOffset& offset() const { return offset_; }
  LocalServer* server() { return server_.get(); }  // null with a running server or in process
  const std::string& address() const { return address_; }
  // The SUMO id of a car ("" for one no longer driven).
  const std::string& sumo_id(const SumoCar& car) const;
  // A hash of the applied answers (ids and poses), for determinism tests.
  std::uint64_t state_hash() const override { return hash_; }

  // The nearest SUMO car ahead of a pose (engine frame) within ±lateral_m of its line of travel: gap
  // (m, its rear to the asker's front, `half_length` ahead of the asker's centre) and speed (m/s),
  // for an autopilot. False when there is none within `gap`.
  bool nearest_ahead(const glm::dvec3& centre, const glm::quat& rotation, double half_length, double lateral_m,
                     double& gap, double& speed) const;

 private:
  struct Pose {
    glm::dvec3 centre{0.0};  // inertial (m)
    double heading = 0;      // inertial, rad counter-clockwise from +x
    double pitch = 0;        // rad, nose up
  };
  struct Car {
    ecs::Entity entity;
    Pose from, to;  // the last two answers
    double length = 4.6, speed = 0;
    std::uint32_t key = 0;  // its SumoCar::key
    std::uint64_t seen = 0;  // the boundary that last reported it
  };
  SumoTraffic() = default;
  void boundary(ecs::World& world);
  void apply(ecs::World& world, const Snapshot& s);
  void place(ecs::World& world, double alpha);
  EgoSample ego_sample(const ecs::World& world) const;

  std::unique_ptr<LocalServer> server_;
  std::unique_ptr<Link> link_;
  SumoOptions options_;
  NetOffset offset_;
  std::string address_, failure_;
  SpawnHook on_spawn_;
  DespawnHook on_despawn_;
  Notice notice_;
  ecs::Entity ego_;
  std::map<std::string, Car> cars_;  // by SUMO id: ordered, so spawns happen in one order every run
  std::vector<std::string> keys_;    // SumoCar::key → id ("" for a free key)
  std::vector<std::uint32_t> free_keys_;
  Snapshot last_;
  int per_exchange_ = 0;  // World steps per SUMO step, fixed at the first step
  std::uint64_t steps_ = 0, boundaries_ = 0, hash_ = 0;
  bool outstanding_ = false;
};


}  // namespace cw::sumo
