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
#include <mutex>
#include <thread>

#include <libsumo/libtraci.h>

#include "clearway/platform/address.hpp"
#include "clearway/sumo/session_impl.hpp"

namespace cw::sumo {

Status parse_address(std::string_view text, Endpoint& out) {
  if (platform::parse_host_port(text, "sumo://", out.host, out.port)) return Status::ok();
  std::string quoted = "'";
  quoted.append(text).append("'");
  return {Errc::bad_format,
          quoted + ": expected sumo://HOST:PORT with a port from 1 to 65535, for example sumo://127.0.0.1:8813"};
}

Result<int> free_loopback_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return Status(Errc::unavailable, std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  const bool bound = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                     getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  const std::string why = bound ? "" : std::strerror(errno);
  close(fd);
  if (!bound) return Status(Errc::unavailable, "cannot find a free port on 127.0.0.1: " + why);
  return static_cast<int>(ntohs(a.sin_port));
}

namespace {

// One Link per process (libtraci's active connection and libsumo's simulation are process-wide). Cleared
// by the worker thread when it ends, so a worker left blocked on a server that stopped answering keeps it.
std::atomic<bool> g_open{false};

}  // namespace

namespace detail {

struct TraciApi {
  using Simulation = libtraci::Simulation;
  using Vehicle = libtraci::Vehicle;
  using VehicleType = libtraci::VehicleType;
  using Edge = libtraci::Edge;
  using Route = libtraci::Route;
  // Over TraCI a value on the subscription is cheaper than a question (session_impl.hpp).
  static constexpr bool kValuesOnce = false;
};

template <>
double ApiSession<TraciApi>::start(const LinkOptions& opt) {
  opt_ = opt;
  libtraci::Simulation::init(opt.at.port, std::max(0, opt.connect_retries), opt.at.host, opt.ego_id);
  started_ = true;
  libtraci::Simulation::setOrder(opt.order);
  const double step = libtraci::Simulation::getDeltaT();
  // The time and the vehicle count come back with every step's answer: no extra round trips.
  libtraci::Simulation::subscribe(std::vector<int>{libsumo::VAR_TIME, libsumo::VAR_MIN_EXPECTED_VEHICLES});
  return step;
}

std::unique_ptr<Session> make_traci_session() {
  return std::make_unique<ApiSession<TraciApi>>();
}

}  // namespace detail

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
};

namespace {

// Whether a worker can block for good: one waiting on a server that stopped answering can, and is left
// to end with the process; libsumo in this process always returns, and is waited for.
bool can_hang(const LinkOptions& o) {
  return !o.in_process;
}

}  // namespace

namespace {

// The worker: SUMO's calls only, one exchange per request.
// Connects (or loads), sets the order and reads the step length; false (the state failed) when that fails.
bool connect(Shared& sh, detail::Session& session, const LinkOptions& opt) {
  std::string failure;
  double step = 0.0;
  try {
    step = session.start(opt);
    if (!(step > 0.0)) failure = "SUMO reports a step length of " + std::to_string(step) + " s";
  } catch (const std::exception& e) {
    failure = std::string(e.what()).empty() ? "cannot connect" : e.what();
  }
  if (!failure.empty()) session.close();
  std::unique_lock lock(sh.m);
  if (sh.state == Shared::State::closing) {  // the caller gave up waiting
    lock.unlock();
    session.close();
    return false;
  }
  sh.step_length = step;
  sh.failure = failure;
  sh.state = failure.empty() ? Shared::State::idle : Shared::State::failed;
  sh.cv.notify_all();
  return failure.empty();
}

void run_worker(std::shared_ptr<Shared> sh, std::shared_ptr<detail::Session> session, LinkOptions opt) {
  if (!connect(*sh, *session, opt)) {
    g_open = false;
    return;
  }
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
    try {
      session->exchange(ego, snap);
    } catch (const std::exception& e) {
      failure = e.what();
      if (failure.empty()) failure = "the connection failed";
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
  session->close();
  g_open = false;
}

}  // namespace

Result<std::unique_ptr<Link>> Link::open(const LinkOptions& options) {
  const std::string where = options.where();
  if (options.order < 1) return Status(Errc::bad_value, where + ": the client order must be 1 or more");
  if (!(options.radius_m > 0.0) || !(options.answer_timeout_s > 0.0)) {
    return Status(Errc::bad_value, where + ": the context radius and the answer timeout must be positive");
  }
  bool expected = false;
  if (!g_open.compare_exchange_strong(expected, true)) {
    return Status(Errc::unavailable, where +
                                         ": this process already has a SUMO connection (libtraci and "
                                         "libsumo allow one per process)");
  }
  std::shared_ptr<detail::Session> session;
  if (options.in_process) {
    Result<std::unique_ptr<detail::Session>> made = detail::make_libsumo_session();
    if (!made) {
      g_open = false;
      return Status(made.code(), where + ": " + made.message());
    }
    session = std::move(*made);
  } else {
    session = detail::make_traci_session();
  }
  // A write to a server that has died raises SIGPIPE, which would end the game; ignored, the write fails
  // with EPIPE instead and libtraci reports it as an error.
  std::signal(SIGPIPE, SIG_IGN);
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // The worker connects, so that a server that accepts and then never answers (one still waiting for
  // its other drivers, or a hung one) costs at most connect_timeout_s here.
  impl->worker = std::thread(run_worker, impl->shared, std::move(session), impl->options);
  Shared& sh = *impl->shared;
  std::unique_lock lock(sh.m);
  const bool answered = sh.cv.wait_for(lock, std::chrono::duration<double>(options.connect_timeout_s),
                                       [&] { return sh.state != Shared::State::connecting; });
  if (!answered || sh.state == Shared::State::failed) {
    const bool others = options.order > 1 || options.waiting_for_others;
    std::string error =
        where + ": " +
        (answered ? sh.failure
                  : "no answer within " + std::to_string(static_cast<int>(options.connect_timeout_s)) +
                        " s after connecting" + (others ? " (are all the drivers connected?)" : ""));
    if (!answered) sh.state = Shared::State::closing;
    lock.unlock();
    if (!answered && can_hang(options))
      impl->worker.detach();
    else
      impl->worker.join();
    return Status(Errc::unavailable, std::move(error));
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
  if (impl_->timed_out && can_hang(impl_->options))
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

Status Link::wait(Snapshot& out) {
  if (!impl_->failure.empty()) return Status(Errc::unavailable, impl_->failure);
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
    impl_->failure = impl_->options.where() + ": no answer within " + std::to_string(impl_->options.answer_timeout_s).substr(0, 4) +
                     (can_hang(impl_->options) ? " s (the server stopped answering)" : " s (its step takes longer)");
  } else if (sh.state == Shared::State::failed) {
    impl_->failure = impl_->options.where() + ": " + sh.failure;
  } else if (sh.state == Shared::State::idle) {
    return Status(Errc::bad_value, impl_->options.where() + ": wait() without a request");
  } else {
    out = std::move(sh.answer);
    sh.state = Shared::State::idle;
    return Status::ok();
  }
  return Status(Errc::unavailable, impl_->failure);
}

double Link::step_length() const {
  return impl_->step_length;
}

}  // namespace cw::sumo
