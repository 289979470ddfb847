#include "clearway/sumo/sumo_traffic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <pugixml.hpp>
#include <thread>

#include "clearway/platform/assert.hpp"
#include "clearway/road/network.hpp"
#include "clearway/scene/components.hpp"

namespace cw::sumo {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}
std::uint64_t bits(double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

// Shortest signed turn from a to b (rad), in (−π, π].
double turn(double a, double b) {
  double d = std::fmod(b - a, 2.0 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
  if (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return d;
}

}  // namespace

namespace {

// pugixml's failure to load a file: the file could not be read, or it is not the XML expected.
Errc load_failure(const pugi::xml_parse_result& r) {
  return r.status == pugi::status_file_not_found || r.status == pugi::status_io_error ? Errc::bad_file
                                                                                        : Errc::bad_format;
}

}  // namespace

Status read_net_offset(const std::string& net_path, NetOffset& out) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(net_path.c_str());
  if (!r) return {load_failure(r), net_path + ": " + r.description()};
  const pugi::xml_node loc = doc.child("net").child("location");
  const char* text = loc.attribute("netOffset").value();
  if (!loc || !*text) return {Errc::bad_format, net_path + ": no <location netOffset=\"x,y\"> in <net>"};
  char* end = nullptr;
  const double x = std::strtod(text, &end);
  if (end == text || *end != ',')
    return {Errc::bad_format, net_path + ": netOffset '" + text + "': expected two numbers, x,y"};
  const char* second = end + 1;
  const double y = std::strtod(second, &end);
  if (end == second || *end != '\0' || !std::isfinite(x) || !std::isfinite(y))
    return {Errc::bad_format, net_path + ": netOffset '" + text + "': expected two numbers, x,y"};
  out = NetOffset{x, y};
  return Status::ok();
}

Status read_config_net(const std::string& config_path, std::string& net_path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(config_path.c_str());
  if (!r) return {load_failure(r), config_path + ": " + r.description()};
  const pugi::xml_node input = doc.child("configuration").child("input");
  const std::string value = input.child("net-file").attribute("value").value();
  if (value.empty() || value.find(',') != std::string::npos)
    return {Errc::bad_format, config_path + ": expected one <net-file value=\"…\"/> in <configuration><input>"};
  const std::filesystem::path p(value);
  net_path = (p.is_absolute() ? p : std::filesystem::path(config_path).parent_path() / p).string();
  return Status::ok();
}

traffic::VehicleType vehicle_type_of(const std::string& vclass) {
  if (vclass == "truck" || vclass == "trailer" || vclass == "bus" || vclass == "coach")
    return traffic::VehicleType::truck;
  if (vclass == "delivery") return traffic::VehicleType::van;
  return traffic::VehicleType::car;
}

Result<std::unique_ptr<SumoTraffic>> SumoTraffic::create(const SumoOptions& o, Notice notice) {
  std::unique_ptr<SumoTraffic> s(new SumoTraffic());
  s->options_ = o;
  s->notice_ = std::move(notice);
  if (o.order < 1 || o.order > std::max(1, o.num_clients)) {
    return Status(Errc::bad_value, "SUMO: client order " + std::to_string(o.order) + " is outside 1.." +
                                       std::to_string(o.num_clients) + " (--num-clients)");
  }
  if (!o.config.empty()) {
    std::string net;
    Status st = read_config_net(o.config, net);
    if (st) st = read_net_offset(net, s->offset_);
    if (!st) return Status(st.code(), "SUMO: " + st.message());
  }
  LinkOptions lo;
  lo.order = o.order;
  lo.ego_id = "clearway_" + std::to_string(o.order);
  lo.ego_length = o.ego_length;
  lo.radius_m = o.radius_m;
  lo.answer_timeout_s = o.num_clients > 1 ? std::max(o.answer_timeout_s, o.peers_timeout_s) : o.answer_timeout_s;
  lo.connect_timeout_s = o.num_clients > 1 ? o.wait_for_drivers_s : 10.0;
  if (o.in_process) {
    if (o.config.empty() || !o.address.empty() || o.num_clients > 1) {
      if (o.config.empty()) {
        return Status(Errc::bad_value, "SUMO in process: name a configuration (--sumo-config FILE.sumocfg)");
      }
      return Status(Errc::bad_value,
                    "SUMO in process has no server and no other drivers: for sumo://HOST:PORT or "
                    "--num-clients, use --traffic sumo");
    }
    ensure_sumo_home();
    lo.in_process = true;
    lo.config = o.config;
    lo.seed = o.seed;
    lo.log_path = o.log_path;
    lo.connect_timeout_s = o.in_process_timeout_s;
    lo.answer_timeout_s = o.in_process_timeout_s;
  } else if (!o.address.empty()) {
    if (const Status st = parse_address(o.address, lo.at); !st) {
      return Status(st.code(), "SUMO: " + st.message());
    }
    lo.connect_retries = 2;  // a server that is not there is reported after about 2 s
    lo.waiting_for_others = o.num_clients > 1;
  } else {
    if (o.config.empty()) {
      return Status(Errc::bad_value,
                    "SUMO: name a configuration (--sumo-config FILE.sumocfg) or a server (sumo://HOST:PORT)");
    }
    s->server_ = std::make_unique<LocalServer>();
    ServerOptions so;
    so.config = o.config;
    so.num_clients = o.num_clients;
    so.seed = o.seed;
    so.log_path = o.log_path;
    if (Status st = s->server_->start(so); !st) return st;
    lo.at = s->server_->endpoint();
    lo.connect_retries = 0;  // it is listening already
    lo.waiting_for_others = o.num_clients > 1;
    if (o.num_clients > 1 && s->notice_)
      s->notice_("SUMO at " + lo.at.text() + " waits for " + std::to_string(o.num_clients - 1) +
                 " more driver(s) for up to " + std::to_string(static_cast<int>(o.wait_for_drivers_s)) +
                 " s: clearway play --traffic sumo://" + lo.at.text() + " --num-clients " +
                 std::to_string(o.num_clients) + " --client-order 2");
  }
  s->address_ = o.in_process ? "this process" : lo.at.text();
  Result<std::unique_ptr<Link>> link = Link::open(lo);
  if (!link && s->server_) {
    // SUMO listens before it reads the routes, so a configuration it refuses shows up as a connection
    // that it drops: its own error, with the file named, says more than the socket's.
    for (int i = 0; i < 30 && s->server_->running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::string log = s->server_->log_text();
    if (!s->server_->running() && !log.empty()) {
      return Status(Errc::unavailable, "sumo: " + o.config + ": " + log);
    }
  }
  if (!link) return link.status();
  s->link_ = std::move(*link);
  return s;
}

SumoTraffic::~SumoTraffic() {
  link_.reset();  // closes the connection before the local server stops
}

std::string SumoTraffic::describe() const {
  if (options_.in_process) return "SUMO in this process (libsumo, " + options_.config + ")";
  std::string d = "SUMO at " + address_;
  d += server_ ? " (started here on " + options_.config + ")"
               : " (driver " + std::to_string(options_.order) + " of " + std::to_string(options_.num_clients) + ")";
  return d;
}

double SumoTraffic::step_length() const {
  return link_ ? link_->step_length() : 0.0;
}

EgoSample SumoTraffic::ego_sample(const ecs::World& world) const {
  EgoSample e;
  const scene::Transform* tf = world.try_get<scene::Transform>(ego_);
  if (!tf) return e;
  const glm::vec3 f = tf->rotation * glm::vec3(0, 0, 1);  // the model's forward, engine frame
  const glm::dvec3 d = road::from_engine(glm::dvec3(f));
  const double h = std::atan2(d.y, d.x);
  const glm::dvec3 c = road::from_engine(tf->position);
  const double half = 0.5 * options_.ego_length;
  e.valid = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(h);
  e.x = c.x + half * std::cos(h) + offset_.x;
  e.y = c.y + half * std::sin(h) + offset_.y;
  e.angle_deg = std::fmod(450.0 - h / kDeg, 360.0);
  return e;
}

void SumoTraffic::apply(ecs::World& world, const Snapshot& snap) {
  ++boundaries_;
  std::uint64_t h = mix(0, bits(snap.time));
  for (const VehicleSample& v : snap.vehicles) {
    Pose p;
    const double heading = (90.0 - v.angle_deg) * kDeg;
    const double half = 0.5 * v.length;
    p.centre = {v.x - offset_.x - half * std::cos(heading), v.y - offset_.y - half * std::sin(heading), v.z};
    p.heading = heading;
    p.pitch = v.slope_deg * kDeg;
    if (!std::isfinite(p.centre.x) || !std::isfinite(p.centre.y) || !std::isfinite(p.centre.z) ||
        !std::isfinite(p.heading) || !std::isfinite(p.pitch))
      continue;  // a vehicle SUMO reports without a pose (not yet inserted) is not shown
    h = mix(h, std::hash<std::string>{}(v.id));
    h = mix(mix(mix(h, bits(p.centre.x)), bits(p.centre.y)), bits(p.heading));
    auto it = cars_.find(v.id);
    if (it == cars_.end()) {
      const ecs::Entity e = world.create();
      if (e.is_null()) continue;  // the World is full: this car is not shown
      Car c;
      c.entity = e;
      c.from = c.to = p;
      it = cars_.emplace(v.id, c).first;
      const traffic::VehicleType type = vehicle_type_of(v.vclass);
      std::uint32_t key = 0;
      if (free_keys_.empty()) {
        key = static_cast<std::uint32_t>(keys_.size());
        keys_.push_back(v.id);
      } else {
        key = free_keys_.back();
        free_keys_.pop_back();
        keys_[key] = v.id;
      }
      it->second.key = key;
      world.add<scene::Transform>(e, scene::Transform{});
      world.add<SumoCar>(e, SumoCar{key, type});
      world.add<traffic::AiCar>(e, traffic::AiCar{type});
      if (on_spawn_) on_spawn_(world, e, type);
    } else {
      it->second.from = it->second.to;
      it->second.to = p;
    }
    it->second.length = v.length;
    it->second.speed = v.speed;
    it->second.seen = boundaries_;
  }
  for (auto it = cars_.begin(); it != cars_.end();) {
    if (it->second.seen == boundaries_) {
      ++it;
      continue;
    }
    const ecs::Entity e = it->second.entity;
    if (world.alive(e)) {
      if (on_despawn_) on_despawn_(world, e);
      [[maybe_unused]] const bool destroyed = static_cast<bool>(world.destroy(e));
      CW_ASSERT(destroyed, "a live entity can be destroyed");
    }
    keys_[it->second.key].clear();
    free_keys_.push_back(it->second.key);
    it = cars_.erase(it);
  }
  hash_ = mix(hash_, h);
}

void SumoTraffic::place(ecs::World& world, double a) {
  for (auto& [id, c] : cars_) {
    scene::Transform* tf = world.try_get<scene::Transform>(c.entity);
    if (!tf) continue;
    const glm::dvec3 centre = c.from.centre + a * (c.to.centre - c.from.centre);
    const double yaw = c.from.heading + a * turn(c.from.heading, c.to.heading);
    const double pitch = c.from.pitch + a * (c.to.pitch - c.from.pitch);
    tf->position = road::to_engine(centre);
    // As traffic::TrafficSim::pose: heading h points the engine direction (cos h, 0, −sin h); a model's
    // front (+z) turns onto it about +y by h + π/2, and climbing tilts the front up, −pitch about x.
    const glm::quat t = glm::angleAxis(static_cast<float>(yaw + 0.5 * std::numbers::pi), glm::vec3(0, 1, 0));
    tf->rotation = t * glm::angleAxis(static_cast<float>(-pitch), glm::vec3(1, 0, 0));
  }
}

void SumoTraffic::boundary(ecs::World& world) {
  if (outstanding_) {
    Snapshot s;
    outstanding_ = false;
    if (const Status st = link_->wait(s); !st) {
      failure_ = st.message() + "; SUMO's cars stay where they were";
      return;
    }
    apply(world, s);
    last_ = std::move(s);
  }
  outstanding_ = link_->request(ego_sample(world));
}

void SumoTraffic::step(ecs::World& world, double dt) {
  if (!link_) return;
  if (per_exchange_ == 0) per_exchange_ = std::max(1, static_cast<int>(std::lround(link_->step_length() / dt)));
  if (!failed()) {
    if (steps_ % static_cast<std::uint64_t>(per_exchange_) == 0) boundary(world);
  }
  const double alpha =
      failed() ? 1.0
               : static_cast<double>(steps_ % static_cast<std::uint64_t>(per_exchange_)) / per_exchange_;
  place(world, alpha);
  ++steps_;
}

const std::string& SumoTraffic::sumo_id(const SumoCar& car) const {
  static const std::string none;
  return car.key < keys_.size() ? keys_[car.key] : none;
}

bool SumoTraffic::nearest_ahead(const glm::dvec3& centre, const glm::quat& rotation, double half_length,
                                double lateral_m, double& gap, double& speed) const {
  const glm::dvec3 f(rotation * glm::vec3(0, 0, 1));
  const glm::dvec3 fwd = glm::normalize(glm::dvec3(f.x, 0.0, f.z));
  const glm::dvec3 side(-fwd.z, 0.0, fwd.x);
  bool found = false;
  for (const auto& [id, c] : cars_) {
    const glm::dvec3 p = road::to_engine(c.to.centre) - centre;
    const double along = glm::dot(p, fwd), across = glm::dot(p, side);
    if (along <= half_length || std::abs(across) > lateral_m) continue;
    const double g = along - half_length - 0.5 * c.length;
    if (g < gap) {
      gap = g;
      speed = c.speed;
      found = true;
    }
  }
  return found;
}

ecs::Status SumoTraffic::add_system(ecs::World& world) {
  return world.schedule().add("traffic", ecs::Phase::simulation,
                              [this](ecs::World& w, const ecs::FrameTime& t) { step(w, t.dt); });
}

}  // namespace cw::sumo
