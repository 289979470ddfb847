// One connection to SUMO, run on a worker thread so that the frame never waits on it: request() hands the
// worker the ego car's pose, the worker writes it into SUMO (moveToXY), advances SUMO by one of its
// steps and reads the vehicles around the ego (a context subscription of `radius_m`), and wait()
// collects that answer at the next step boundary. SUMO is either a server reached over TraCI (libtraci,
// Debian's libtracicpp) or, with `in_process`, a simulation in this process (libsumo, Debian's
// libsumocpp, through the module clearway_libsumo): the same calls either way (session_impl.hpp).
//
// Frames. Everything here is in SUMO's network frame: x east, y north (m), angles in degrees clockwise
// from north, positions of a vehicle's front bumper, as TraCI reports them. sumo_traffic.hpp maps them
// onto Clearway's road (the net file's netOffset).
//
// Failure. A server that is not there is reported by open() after `connect_retries` one-second tries, one
// that accepts but does not answer after `connect_timeout_s`; one that dies, closes or answers with an
// error mid-drive makes wait() fail with the address and what happened; one that stops answering makes
// wait() fail after `answer_timeout_s`. Nothing blocks longer.
//
// libtraci keeps one active connection per process, not per thread, and libsumo one simulation, so one
// Link may be open at a time in a process (open() refuses a second). Several drivers on one server are
// several processes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/platform/status.hpp"

namespace cw::sumo {

struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string text() const { return host + ":" + std::to_string(port); }
};

// "sumo://HOST:PORT" (or "HOST:PORT") → endpoint. Errc::bad_format, with the text and the form expected, when
// it is not one.
Status parse_address(std::string_view text, Endpoint& out);

// A free TCP port on 127.0.0.1 (bound once to port 0 and released); Errc::unavailable when there is none.
Result<int> free_loopback_port();

struct VehicleSample {
  std::string id;
  double x = 0, y = 0, z = 0;  // front bumper, network frame (m)
  double angle_deg = 0;        // clockwise from north
  double slope_deg = 0;        // positive uphill
  double speed = 0;            // m/s
  double length = 4.6;         // m
  std::string vclass;          // SUMO vehicle class of its type ("passenger", "truck", "delivery", …)
};

struct Snapshot {
  double time = 0;                       // SUMO's simulation time (s) after the step
  std::vector<VehicleSample> vehicles;   // within the radius, the own ego left out, sorted by id
  std::size_t total = 0;                 // vehicles in the whole simulation
  double exchange_ms = 0;                // wall time of the exchange on the worker: the sum of
  double write_ms = 0, step_ms = 0, read_ms = 0;  // the ego's commands, the step (SUMO's work, its answer
                                                  // and libtraci's parsing of it) and reading the answer
  // LinkOptions::measure_context only: the context computed, sent and parsed on its own (one round trip
  // included), and one plain round trip.
  double context_ms = 0, round_trip_ms = 0;
};

struct EgoSample {
  bool valid = false;  // false: the ego is not written this step (it stays where it was)
  double x = 0, y = 0, angle_deg = 0;  // its front bumper; SUMO takes the distance it moved as its speed
};

struct LinkOptions {
  Endpoint at;
  int order = 1;              // this client's place among --num-clients (TraCI setOrder)
  std::string ego_id = "clearway_ego_1";
  double ego_length = 4.6;    // m
  double radius_m = 600.0;    // context subscription around the ego
  double clear_m = 40.0;      // SUMO vehicles in the ego's lane this near it when it appears are removed
  // Benchmarks: each step is answered without the context, which is then fetched on its own and timed
  // (Snapshot::context_ms), so what it costs is measured apart from SUMO's step.
  bool measure_context = false;
  int connect_retries = 5;    // one-second tries (libtraci's numRetries)
  // The longest wait for SUMO's first answer once connected: a server started with --num-clients N
  // answers when all N drivers are there.
  double connect_timeout_s = 10.0;
  bool waiting_for_others = false;  // the server waits for more drivers: said in a timeout's message
  double answer_timeout_s = 1.0;

  // SUMO in this process (libsumo) instead of a server at `at`: it loads `config` with `seed`, writes its
  // messages to `log_path` (empty: a file in the temporary folder), and has no other clients.
  bool in_process = false;
  std::string config;
  std::uint64_t seed = 1;
  std::string log_path;

  // "SUMO at HOST:PORT", or "SUMO in this process": how messages name it.
  std::string where() const { return in_process ? "SUMO in this process" : "SUMO at " + at.text(); }
};

// The value of SUMO's --seed for a seed: SUMO reads an int, so larger seeds wrap (mod 2^31 − 1), the same
// for a server and in process.
inline std::string seed_option(std::uint64_t seed) {
  return std::to_string(seed % 2147483647u);
}

class Link {
 public:
  // Connects (or loads, in process) and sets the client order. Fails ("SUMO at HOST:PORT: …") with
  // bad_value on bad options, unavailable when SUMO cannot be reached or loaded.
  static Result<std::unique_ptr<Link>> open(const LinkOptions& options);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Starts one exchange (false while one is outstanding or after a failure).
  bool request(const EgoSample& ego);
  // The answer of the outstanding exchange, waiting at most answer_timeout_s. Errc::unavailable when SUMO
  // failed or did not answer, after which the link stays failed; bad_value without a request.
  Status wait(Snapshot& out);
  double step_length() const;  // SUMO's step (s), read at open()

 private:
  struct Impl;
  explicit Link(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::sumo
