#include "clearway/platform/process.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cw::platform {

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd,
                          const std::string& stderr_path) {
  ProcessResult r;
  if (argv.empty() || argv[0].empty()) {
    r.error = "no program to run";
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child reports a failure to start (chdir, open, exec) as an errno and a step through this pipe;
  // it is closed on a successful exec, so the parent reads nothing then.
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    r.error = std::string("fork: ") + std::strerror(errno);
    close(report[0]);
    close(report[1]);
    return r;
  }
  if (pid == 0) {
    close(report[0]);
    auto fail = [&](int step) {
      const int e[2] = {step, errno};
      [[maybe_unused]] const ssize_t n = write(report[1], e, sizeof e);
      _exit(127);
    };
    // The standard error file first: a relative path names it from the caller's folder, not cwd.
    if (!stderr_path.empty()) {
      const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err < 0 || dup2(err, 2) < 0) fail(3);
    }
    const int in = open("/dev/null", O_RDONLY);
    if (in < 0 || dup2(in, 0) < 0) fail(2);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) fail(1);
    execvp(args[0], args.data());
    fail(4);
  }
  close(report[1]);
  int e[2] = {0, 0};
  ssize_t got = 0;
  do {
    got = read(report[0], e, sizeof e);
  } while (got < 0 && errno == EINTR);
  close(report[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (got == static_cast<ssize_t>(sizeof e)) {
    const std::string what = e[0] == 1   ? "cannot enter the folder '" + cwd + "'"
                             : e[0] == 2 ? std::string("cannot open /dev/null")
                             : e[0] == 3 ? "cannot write '" + stderr_path + "'"
                                         : "cannot run '" + argv[0] + "'";
    r.error = what + ": " + std::strerror(e[1]);
    return r;
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code != 0) r.error = "'" + argv[0] + "' exited with status " + std::to_string(r.exit_code);
  } else if (WIFSIGNALED(status)) {
    r.error = "'" + argv[0] + "' was killed by signal " + std::to_string(WTERMSIG(status));
  }
  return r;
}

}  // namespace cw::platform
