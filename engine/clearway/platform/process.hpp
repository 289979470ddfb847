// Running another program without a shell: the program and its arguments are passed to execvp as a
// vector, so nothing in a path, a name or an option is ever interpreted (no quoting, no $(...), no
// globbing). Used for gnuplot by the culling benchmark.
#pragma once

#include <string>
#include <vector>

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
// input is /dev/null.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd = {},
                          const std::string& stderr_path = {});

}  // namespace cw::platform
