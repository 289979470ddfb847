#include "clearway/game/traffic_source.hpp"

#include <algorithm>
#include <cstdio>

#include "clearway/scene/components.hpp"
#include "clearway/traffic/traffic_system.hpp"
#if CW_WITH_SUMO
#include "clearway/sumo/sumo_traffic.hpp"
#endif

namespace cw::game {

namespace {

// SUMO: a local server on the scene's (or the given) configuration, or a running one.
Status make_sumo(const SceneDesc& desc, [[maybe_unused]] const RoadSceneOptions& options,
                 [[maybe_unused]] std::uint32_t seed, [[maybe_unused]] SceneTraffic& out) {
#if CW_WITH_SUMO
  sumo::SumoOptions so;
  so.config = options.sumo_config.empty() ? desc.sumo : options.sumo_config;
  so.address = options.sumo_address;
  so.num_clients = options.sumo_clients;
  so.order = options.sumo_order;
  so.seed = seed;
  so.log_path = options.sumo_log;
  so.in_process = options.sumo_in_process;
  // SUMO's cars within the traffic radius, as the embedded traffic keeps its own.
  so.radius_m = std::max(100.0, desc.traffic_radius_m);
  if (so.config.empty()) {
    return {Errc::bad_value,
            desc.name +
                ": --traffic sumo: the scene names no SUMO configuration (\"sumo\" in its file); "
                "give one with --sumo-config FILE.sumocfg"};
  }
  Result<std::unique_ptr<sumo::SumoTraffic>> server =
      sumo::SumoTraffic::create(so, [](const std::string& what) {
        std::printf("clearway: %s\n", what.c_str());
        std::fflush(stdout);
      });
  if (!server) return server.status();
  sumo::SumoTraffic* s = server->get();
  out.backend = std::move(*server);
  out.leader_ahead = [s](const scene::Transform& ego, double& gap, double& speed) {
    // Within half a lane (1.75 m) of the ego's line of travel: the cars in its lane; 2.3 m is half the
    // ego's length, its centre to its front bumper.
    return s->nearest_ahead(ego.position, ego.rotation, 2.3, 1.75, gap, speed);
  };
  return Status::ok();
#else
  return {Errc::unavailable, desc.name +
                                 ": --traffic sumo: this build has no SUMO back end (it needs Debian's sumo "
                                 "package: install it and rebuild)"};
#endif
}

}  // namespace

Status make_traffic(const SceneDesc& desc, const RoadSceneOptions& options, const road::RoadNetwork& net,
                    const road::LaneGraph& graph, ecs::World& world, SceneTraffic& out) {
  out = SceneTraffic{};
  out.source = options.traffic_source;
  const std::uint32_t seed =
      options.traffic_seed >= 0 ? static_cast<std::uint32_t>(options.traffic_seed) : desc.traffic_seed;
  const double cars_per_km_per_lane =
      options.cars_per_km_per_lane >= 0.0 ? options.cars_per_km_per_lane : desc.cars_per_km_per_lane;
  if (options.traffic_source == TrafficSource::sumo) {
    if (!desc.wants("traffic")) {
      return {Errc::bad_value,
              desc.name + ": --traffic sumo: the scene has no traffic system (its \"systems\" leave it out)"};
    }
    return make_sumo(desc, options, seed, out);
  }
  if (!desc.wants("traffic") || !(cars_per_km_per_lane > 0)) return Status::ok();
  traffic::TrafficConfig tc;
  tc.seed = seed;
  traffic::DensityOptions density;
  density.cars_per_km_per_lane = cars_per_km_per_lane;
  density.van_fraction = desc.van_fraction;
  density.truck_fraction = desc.truck_fraction;
  density.radius = desc.traffic_radius_m;
  density.seed = seed;
  Result<std::unique_ptr<traffic::TrafficSystem>> embedded =
      traffic::TrafficSystem::create(net, graph, tc, density, world);
  if (!embedded) return {embedded.code(), desc.name + ": traffic: " + embedded.message()};
  out.embedded = embedded->get();
  out.backend = std::move(*embedded);
  return Status::ok();
}

}  // namespace cw::game
