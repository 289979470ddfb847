#include "clearway/sumo/server.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace cw::sumo {

void ensure_sumo_home() {
  const char* home = std::getenv("SUMO_HOME");
  if (home && *home) return;
  std::error_code ec;
  if (std::filesystem::is_directory("/usr/share/sumo/data", ec)) setenv("SUMO_HOME", "/usr/share/sumo", 0);
}

namespace {

// Whether some socket listens on TCP `port`, read from /proc/net/tcp{,6} (state 0A). Connecting to find
// out would not do: SUMO takes the first connection as its client.
bool listening(int port) {
  char want[8];
  std::snprintf(want, sizeof want, ":%04X", port);
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string slot, local, remote, state;
      f >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() > 5 && local.ends_with(want)) return true;
    }
  }
  return false;
}

}  // namespace

std::string LocalServer::log_text() const {
  std::ifstream in(log_path_);
  std::stringstream all;
  all << in.rdbuf();
  std::string errors, rest, line;
  std::istringstream lines(all.str());
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    (line.starts_with("Error") ? errors : rest) += line + "\n";
  }
  std::string text = errors.empty() ? rest : errors;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

Status LocalServer::start(const ServerOptions& o) {
  stop();
  config_ = o.config;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.config, ec)) {
    return Status(Errc::bad_file, "sumo: " + o.config + ": no such configuration file");
  }
  if (o.num_clients < 1 || o.num_clients > 64) {
    return Status(Errc::bad_value,
                  "sumo: --num-clients must be from 1 to 64, not " + std::to_string(o.num_clients));
  }
  ensure_sumo_home();
  at_ = Endpoint{"127.0.0.1", o.port};
  if (at_.port == 0) {
    Result<int> port = free_loopback_port();
    if (!port) return port.status();
    at_.port = *port;
  }
  log_path_ = o.log_path;
  if (log_path_.empty())
    log_path_ = (std::filesystem::temp_directory_path() / ("clearway-sumo-" + std::to_string(getpid()) + "-" +
                                                          std::to_string(at_.port) + ".log"))
                    .string();
  std::vector<std::string> argv = {o.program,       "-c",
                                   o.config,        "--remote-port",
                                   std::to_string(at_.port), "--num-clients",
                                   std::to_string(o.num_clients), "--seed",
                                   seed_option(o.seed),           "--no-step-log",
                                   "true"};
  argv.insert(argv.end(), o.extra.begin(), o.extra.end());
  if (Status st = process_.start(argv, {}, log_path_, log_path_ + ".out"); !st) {
    return Status(st.code(), "sumo: " + st.message() + " (Debian package 'sumo')");
  }
  // Polls every 10 ms until it listens, it ends (a configuration it refuses) or the time is up.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.start_timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!process_.running()) {
      const std::string log = log_text();
      return Status(Errc::unavailable, "sumo: " + o.config + ": " + (log.empty() ? process_.ended() : log));
    }
    if (listening(at_.port)) return Status::ok();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  process_.stop();
  return Status(Errc::unavailable, "sumo: " + o.config + ": not listening on " + at_.text() + " after " +
                                       std::to_string(static_cast<int>(o.start_timeout_s)) + " s");
}

void LocalServer::kill_now() {
  process_.signal(SIGKILL);
}

}  // namespace cw::sumo
