#include "clearway/sumo/link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <csignal>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include <libsumo/libtraci.h>

#include "clearway/platform/address.hpp"

namespace cw::sumo {

bool parse_address(std::string_view text, Endpoint& out, std::string& error) {
  if (platform::parse_host_port(text, "sumo://", out.host, out.port)) return true;
  std::string quoted = "'";
  quoted.append(text).append("'");
  error = quoted + ": expected sumo://HOST:PORT with a port from 1 to 65535, for example sumo://127.0.0.1:8813";
  return false;
}

int free_loopback_port(std::string& error) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return 0;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  else
    error = std::string("cannot find a free port on 127.0.0.1: ") + std::strerror(errno);
  close(fd);
  return port;
}

namespace {

// One Link per process (libtraci's active connection is process-wide). Cleared by the worker thread
// when it ends, so a worker left blocked on a server that stopped answering keeps it.
std::atomic<bool> g_open{false};

template <class T>
const T* as(const libsumo::TraCIResults& r, int var) {
  const auto it = r.find(var);
  return it == r.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
}

}  // namespace

// The state the caller and the worker share; a shared_ptr, so that a worker still blocked in a read
// after the Link is gone (a server that stopped answering) keeps what it touches alive.
struct Shared {
  std::mutex m;
  std::condition_variable cv;
  enum class State { connecting, idle, requested, answered, failed, closing } state = State::connecting;
  double step_length = 0.0;  // SUMO's, read when connected
  EgoSample ego;
  Snapshot answer;
  std::string failure;
};

struct Link::Impl {
  LinkOptions options;
  double step_length = 0.1;
  std::shared_ptr<Shared> shared = std::make_shared<Shared>();
  std::thread worker;
  bool timed_out = false;
  std::string failure;  // the caller's copy

  std::string where() const { return "SUMO at " + options.at.text(); }
};

namespace {

// The worker: TraCI calls only, one exchange per request.
// Connects, sets the order and reads the step length; false (the state failed) when that fails.
bool connect(Shared& sh, const LinkOptions& opt) {
  bool connected = false;
  std::string failure;
  double step = 0.0;
  try {
    libtraci::Simulation::init(opt.at.port, std::max(0, opt.connect_retries), opt.at.host, opt.ego_id);
    connected = true;
    libtraci::Simulation::setOrder(opt.order);
    step = libtraci::Simulation::getDeltaT();
    // The time and the vehicle count come back with every step's answer: no extra round trips.
    libtraci::Simulation::subscribe(std::vector<int>{libsumo::VAR_TIME, libsumo::VAR_MIN_EXPECTED_VEHICLES});
    if (!(step > 0.0)) failure = "SUMO reports a step length of " + std::to_string(step) + " s";
  } catch (const std::exception& e) {
    failure = std::string(e.what()).empty() ? "cannot connect" : e.what();
  }
  if (!failure.empty() && connected) {
    try {
      libtraci::Simulation::close();
    } catch (const std::exception&) {
      // The server dropped the connection: nothing to close.
    }
  }
  std::unique_lock lock(sh.m);
  if (sh.state == Shared::State::closing) {  // the caller gave up waiting
    lock.unlock();
    if (failure.empty()) {
      try {
        libtraci::Simulation::close();
      } catch (const std::exception&) {
        // Nothing more to do with this connection.
      }
    }
    return false;
  }
  sh.step_length = step;
  sh.failure = failure;
  sh.state = failure.empty() ? Shared::State::idle : Shared::State::failed;
  sh.cv.notify_all();
  return failure.empty();
}

// Puts the ego into SUMO as a vehicle of its own type ("<ego>_type": a passenger car of its length) on
// a one-edge route; moveToXY with keepRoute 2 then places it wherever it is. SUMO neither steers it
// nor changes its speed or lane (speed and lane-change modes 0).
void add_ego(const LinkOptions& opt, bool& type_ready) {
  const std::string route = opt.ego_id + "_route", type = opt.ego_id + "_type";
  if (!type_ready) {
    std::string edge;
    for (const std::string& e : libtraci::Edge::getIDList())
      if (!e.empty() && e[0] != ':') {
        edge = e;
        break;
      }
    libtraci::Route::add(route, {edge});
    libtraci::VehicleType::copy("DEFAULT_VEHTYPE", type);
    libtraci::VehicleType::setLength(type, opt.ego_length);
    libtraci::VehicleType::setVehicleClass(type, "passenger");
    type_ready = true;
  }
  libtraci::Vehicle::add(opt.ego_id, route, type, "now");
  libtraci::Vehicle::setSpeedMode(opt.ego_id, 0);
  libtraci::Vehicle::setLaneChangeMode(opt.ego_id, 0);
}

void run_worker(std::shared_ptr<Shared> sh, LinkOptions opt) {
  if (!connect(*sh, opt)) {
    g_open = false;
    return;
  }
  bool in_sumo = false, ego_type_ready = false, cleared = false;
  // Per vehicle type, asked once: its class (the model it is drawn with) and length. A vehicle's length is
  // its type's (TraCI can change one vehicle's, which nothing here does), so each step's answer carries
  // five values per vehicle, not six: every value costs SUMO about 0.5 µs per vehicle to send.
  struct TypeInfo {
    std::string vclass;
    double length = 4.6;
  };
  std::map<std::string, TypeInfo> types;
  const std::vector<int> vars = {libsumo::VAR_POSITION3D, libsumo::VAR_ANGLE, libsumo::VAR_SLOPE,
                                 libsumo::VAR_SPEED, libsumo::VAR_TYPE};
  for (;;) {
    EgoSample ego;
    {
      std::unique_lock lock(sh->m);
      sh->cv.wait(lock, [&] { return sh->state == Shared::State::requested || sh->state == Shared::State::closing; });
      if (sh->state == Shared::State::closing) break;
      ego = sh->ego;
    }
    Snapshot snap;
    std::string failure;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      bool added_now = false;
      if (ego.valid) {
        if (in_sumo) {
          try {
            libtraci::Vehicle::moveToXY(opt.ego_id, "", -1, ego.x, ego.y, ego.angle_deg, 2);
          } catch (const libsumo::TraCIException&) {
            in_sumo = false;  // SUMO let it arrive or someone removed it: it enters again
          }
        }
        if (!in_sumo) {
          add_ego(opt, ego_type_ready);
          libtraci::Vehicle::moveToXY(opt.ego_id, "", -1, ego.x, ego.y, ego.angle_deg, 2);
          in_sumo = added_now = true;
        }
        // No setSpeed: SUMO takes the distance moveToXY moved it over one step as its speed, which is
        // the speed it drove (and a round trip fewer).
      }
      using Clock = std::chrono::steady_clock;
      const auto t_step = Clock::now();
      libtraci::Simulation::step();
      const auto t_stepped = Clock::now();
      snap.write_ms = std::chrono::duration<double, std::milli>(t_step - t0).count();
      snap.step_ms = std::chrono::duration<double, std::milli>(t_stepped - t_step).count();
      std::vector<std::string> removed;
      if (opt.measure_context && in_sumo && !added_now) {
        // Benchmarks: the context's cost on its own. The subscription was dropped after the previous
        // answer, so this step carried none; subscribing again computes and sends this step's context
        // at once. One round trip more than the step's answer carries it in, timed too.
        const auto s0 = Clock::now();
        libtraci::Vehicle::subscribeContext(opt.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt.radius_m, vars);
        const auto s1 = Clock::now();
        [[maybe_unused]] const double now = libtraci::Simulation::getTime();  // a plain round trip
        const auto s2 = Clock::now();
        snap.context_ms = std::chrono::duration<double, std::milli>(s1 - s0).count();
        snap.round_trip_ms = std::chrono::duration<double, std::milli>(s2 - s1).count();
      }
      if (added_now) {
        // The subscription's answer carries the values of this step, so no further step is needed.
        libtraci::Vehicle::subscribeContext(opt.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt.radius_m, vars);
        // Room for the ego where it first appears: SUMO placed its own vehicles without knowing of it, so
        // those in its lane within clear_m of it go (as the embedded traffic clears the player's lane).
        if (!cleared && opt.clear_m > 0.0) {
          const std::string lane = libtraci::Vehicle::getLaneID(opt.ego_id);
          const double at = libtraci::Vehicle::getLanePosition(opt.ego_id);
          for (const auto& [id, r] : libtraci::Vehicle::getContextSubscriptionResults(opt.ego_id)) {
            // Other drivers' cars (clearway_K) are people: they stay.
            if (id.starts_with("clearway_") || libtraci::Vehicle::getLaneID(id) != lane) continue;
            if (std::abs(libtraci::Vehicle::getLanePosition(id) - at) < opt.clear_m) {
              libtraci::Vehicle::remove(id);
              removed.push_back(id);
            }
          }
        }
        cleared = true;
      }
      const libsumo::TraCIResults sim = libtraci::Simulation::getSubscriptionResults("");
      if (const auto* t = as<libsumo::TraCIDouble>(sim, libsumo::VAR_TIME)) snap.time = t->value;
      if (const auto* n = as<libsumo::TraCIInt>(sim, libsumo::VAR_MIN_EXPECTED_VEHICLES))
        snap.total = static_cast<std::size_t>(std::max(0, n->value));
      if (in_sumo) {
        const libsumo::SubscriptionResults around = libtraci::Vehicle::getContextSubscriptionResults(opt.ego_id);
        snap.vehicles.reserve(around.size());
        for (const auto& [id, r] : around) {  // a std::map: sorted by id
          if (id == opt.ego_id || std::find(removed.begin(), removed.end(), id) != removed.end()) continue;
          VehicleSample v;
          v.id = id;
          if (const auto* p = as<libsumo::TraCIPosition>(r, libsumo::VAR_POSITION3D)) {
            v.x = p->x;
            v.y = p->y;
            v.z = p->z;
          }
          if (const auto* a = as<libsumo::TraCIDouble>(r, libsumo::VAR_ANGLE)) v.angle_deg = a->value;
          if (const auto* s = as<libsumo::TraCIDouble>(r, libsumo::VAR_SLOPE)) v.slope_deg = s->value;
          if (const auto* s = as<libsumo::TraCIDouble>(r, libsumo::VAR_SPEED)) v.speed = s->value;
          if (const auto* t = as<libsumo::TraCIString>(r, libsumo::VAR_TYPE)) {
            auto it = types.find(t->value);
            if (it == types.end())
              it = types.emplace(t->value, TypeInfo{libtraci::VehicleType::getVehicleClass(t->value),
                                                    libtraci::VehicleType::getLength(t->value)})
                       .first;
            v.vclass = it->second.vclass;
            v.length = it->second.length;
          }
          snap.vehicles.push_back(std::move(v));
        }
      }
    } catch (const std::exception& e) {
      failure = e.what();
      if (failure.empty()) failure = "the connection failed";
    }
    const auto t1 = std::chrono::steady_clock::now();
    snap.exchange_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    snap.read_ms = std::max(0.0, snap.exchange_ms - snap.write_ms - snap.step_ms - snap.context_ms - snap.round_trip_ms);
    if (opt.measure_context && in_sumo && failure.empty()) {
      try {
        libtraci::Vehicle::unsubscribeContext(opt.ego_id, libsumo::CMD_GET_VEHICLE_VARIABLE, opt.radius_m);
      } catch (const std::exception& e) {
        failure = e.what();
      }
    }
    std::lock_guard lock(sh->m);
    if (sh->state == Shared::State::closing) break;
    if (!failure.empty()) {
      sh->failure = failure;
      sh->state = Shared::State::failed;
      sh->cv.notify_all();
      break;
    }
    sh->answer = std::move(snap);
    sh->state = Shared::State::answered;
    sh->cv.notify_all();
  }
  try {
    libtraci::Simulation::close();
  } catch (const std::exception&) {
    // A server already gone: nothing to close.
  }
  g_open = false;
}

}  // namespace

std::unique_ptr<Link> Link::open(const LinkOptions& options, std::string& error) {
  const std::string where = "SUMO at " + options.at.text();
  if (options.order < 1) {
    error = where + ": the client order must be 1 or more";
    return nullptr;
  }
  if (!(options.radius_m > 0.0) || !(options.answer_timeout_s > 0.0)) {
    error = where + ": the context radius and the answer timeout must be positive";
    return nullptr;
  }
  bool expected = false;
  if (!g_open.compare_exchange_strong(expected, true)) {
    error = where + ": this process already has a SUMO connection (libtraci allows one per process)";
    return nullptr;
  }
  // A write to a server that has died raises SIGPIPE, which would end the game; ignored, the write fails
  // with EPIPE instead and libtraci reports it as an error.
  std::signal(SIGPIPE, SIG_IGN);
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // The worker connects, so that a server that accepts and then never answers (one still waiting for
  // its other drivers, or a hung one) costs at most connect_timeout_s here.
  impl->worker = std::thread(run_worker, impl->shared, impl->options);
  Shared& sh = *impl->shared;
  std::unique_lock lock(sh.m);
  const bool answered = sh.cv.wait_for(lock, std::chrono::duration<double>(options.connect_timeout_s),
                                       [&] { return sh.state != Shared::State::connecting; });
  if (!answered || sh.state == Shared::State::failed) {
    error = where + ": " +
            (answered ? sh.failure
                      : "no answer within " + std::to_string(static_cast<int>(options.connect_timeout_s)) +
                            " s after connecting" +
                            (options.order > 1 || options.waiting_for_others ? " (are all the drivers connected?)" : ""));
    if (!answered) {
      sh.state = Shared::State::closing;
      lock.unlock();
      impl->worker.detach();  // blocked in a read that nothing can interrupt: it ends with the process
    } else {
      lock.unlock();
      impl->worker.join();
    }
    return nullptr;
  }
  impl->step_length = sh.step_length;
  lock.unlock();
  return std::unique_ptr<Link>(new Link(std::move(impl)));
}

Link::Link(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Link::~Link() {
  {
    std::lock_guard lock(impl_->shared->m);
    impl_->shared->state = Shared::State::closing;
  }
  impl_->shared->cv.notify_all();
  if (!impl_->worker.joinable()) return;
  // A worker blocked on a server that stopped answering cannot be woken: it is left to end with the
  // process (its state is shared, so nothing it touches goes away).
  if (impl_->timed_out)
    impl_->worker.detach();
  else
    impl_->worker.join();
}

bool Link::request(const EgoSample& ego) {
  Shared& sh = *impl_->shared;
  std::lock_guard lock(sh.m);
  if (sh.state != Shared::State::idle) return false;
  sh.ego = ego;
  sh.state = Shared::State::requested;
  sh.cv.notify_all();
  return true;
}

bool Link::wait(Snapshot& out, std::string& error) {
  if (!impl_->failure.empty()) {
    error = impl_->failure;
    return false;
  }
  Shared& sh = *impl_->shared;
  std::unique_lock lock(sh.m);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(impl_->options.answer_timeout_s));
  const bool done = sh.cv.wait_until(lock, deadline, [&] {
    return sh.state == Shared::State::answered || sh.state == Shared::State::failed ||
           sh.state == Shared::State::idle;
  });
  if (!done) {
    impl_->timed_out = true;
    impl_->failure = impl_->where() + ": no answer within " + std::to_string(impl_->options.answer_timeout_s).substr(0, 4) +
                     " s (the server stopped answering)";
  } else if (sh.state == Shared::State::failed) {
    impl_->failure = impl_->where() + ": " + sh.failure;
  } else if (sh.state == Shared::State::idle) {
    error = impl_->where() + ": wait() without a request";
    return false;
  } else {
    out = std::move(sh.answer);
    sh.state = Shared::State::idle;
    return true;
  }
  error = impl_->failure;
  return false;
}

double Link::step_length() const {
  return impl_->step_length;
}

}  // namespace cw::sumo
