// A local SUMO server for one drive: `sumo -c CONFIG --remote-port P --num-clients N --seed S`, started
// without a shell (platform::ChildProcess) on a free loopback port, its messages kept in a log file, and
// stopped with the object. A configuration SUMO refuses comes back as SUMO's own error lines, with the
// file named.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clearway/platform/process.hpp"
#include "clearway/sumo/link.hpp"

namespace cw::sumo {

struct ServerOptions {
  std::string config;          // a .sumocfg file
  int num_clients = 1;         // clients that must all step before SUMO advances
  std::uint64_t seed = 1;      // SUMO's --seed (departures, speed factors)
  int port = 0;                // 0: a free one
  std::string program = "sumo";
  std::string log_path;        // empty: a file in the temporary folder
  std::vector<std::string> extra;  // further SUMO options
  double start_timeout_s = 10.0;   // until the server listens
};

class LocalServer {
 public:
  LocalServer() = default;
  ~LocalServer() { stop(); }
  LocalServer(const LocalServer&) = delete;
  LocalServer& operator=(const LocalServer&) = delete;

  // Starts SUMO and waits until it accepts connections. Fails ("sumo: FILE: …") with bad_file when the
  // configuration is not there, bad_value on bad options, unavailable when SUMO does not start or listen.
  Status start(const ServerOptions& options);
  const Endpoint& endpoint() const { return at_; }
  bool running() { return process_.running(); }
  void kill_now();  // SIGKILL, as a crash would end it (tests)
  // SUMO ends at once on SIGTERM while it steps; one blocked waiting for drivers gets SIGKILL after 0.5 s.
  void stop() { process_.stop(0.5); }
  std::string log_text() const;  // what SUMO wrote, its errors first
  pid_t pid() const { return process_.pid(); }

 private:
  platform::ChildProcess process_;
  Endpoint at_;
  std::string log_path_, config_;
};

// SUMO_HOME for netconvert and sumo (Debian's sumo-tools puts its data in /usr/share/sumo), set when
// it is not already set and that folder exists.
void ensure_sumo_home();

}  // namespace cw::sumo
