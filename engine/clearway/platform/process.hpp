// Running another program without a shell: the program and its arguments are passed to execvp as a
// vector, so nothing in a path, a name or an option is ever interpreted (no quoting, no $(...), no
// globbing). Used for gnuplot by the culling benchmark and for a local SUMO server by the SUMO traffic
// back end.
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

#include "clearway/platform/status.hpp"

namespace cw::platform {

struct ProcessResult {
  bool started = false;  // false: it could not be run (not found, not executable, bad folder)
  int exit_code = -1;    // its exit status when it exited normally; -1 when it was killed by a signal
  std::string error;     // why it did not start, or how it ended when that was not exit 0
  bool ok() const { return started && exit_code == 0; }
};

// Runs argv[0] (searched on PATH when it has no '/') with `argv`, and waits for it to end. `cwd`, if not
// empty, is its working folder; `stderr_path`, if not empty, is a file (created or truncated) that
// receives its standard error, a relative path taken from the caller's working folder. Its standard
// input is /dev/null. `stdout_path`, if not empty, receives its standard output the same way (else it
// shares the caller's).
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd = {},
                          const std::string& stderr_path = {}, const std::string& stdout_path = {});

// A program started as run_process starts it, that runs beside the caller until it ends or is stopped.
// `stdout_path`, if not empty, receives its standard output (else it shares the caller's). The
// destructor stops a program still running (SIGTERM, then SIGKILL after 1 s) and reaps it.
class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Errc::unavailable when it could not be started (the same reasons as run_process).
  Status start(const std::vector<std::string>& argv, const std::string& cwd = {},
               const std::string& stderr_path = {}, const std::string& stdout_path = {});
  // Whether it is still running (reaps it when it has ended).
  bool running();
  // How it ended ("exited with status 1", "was killed by signal 9"), empty while it runs.
  const std::string& ended() const { return ended_; }
  // Sends `signal`; then stop() waits up to `wait_s` seconds for it to end before SIGKILL.
  void signal(int signal);
  void stop(double wait_s = 1.0);
  pid_t pid() const { return pid_; }

 private:
  void note_status(int status);
  pid_t pid_ = -1;
  std::string name_, ended_;
};

}  // namespace cw::platform
