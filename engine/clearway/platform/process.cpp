#include "clearway/platform/process.hpp"

#include <cerrno>
#include <cstring>
#include <csignal>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cw::platform {

namespace {

// Forks and execs argv with standard input /dev/null and the given redirections. Returns the child's pid,
// or -1 with `error` set when it could not be started: a failed chdir, open or exec in the child comes
// back as an errno and a step through a close-on-exec pipe, which stays empty on a successful exec.
pid_t spawn(const std::vector<std::string>& argv, const std::string& cwd, const std::string& stderr_path,
            const std::string& stdout_path, std::string& error, int& status_if_failed) {
  if (argv.empty() || argv[0].empty()) {
    error = "no program to run";
    return -1;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    error = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    error = std::string("fork: ") + std::strerror(errno);
    close(report[0]);
    close(report[1]);
    return -1;
  }
  if (pid == 0) {
    close(report[0]);
    auto fail = [&](int step) {
      const int e[2] = {step, errno};
      [[maybe_unused]] const ssize_t n = write(report[1], e, sizeof e);
      _exit(127);
    };
    // The output files first: a relative path names them from the caller's folder, not cwd.
    if (!stderr_path.empty()) {
      const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err < 0 || dup2(err, 2) < 0) fail(3);
    }
    if (!stdout_path.empty()) {
      const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out < 0 || dup2(out, 1) < 0) fail(5);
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
  if (got == static_cast<ssize_t>(sizeof e)) {
    while (waitpid(pid, &status_if_failed, 0) < 0 && errno == EINTR) {
    }
    const std::string what = e[0] == 1   ? "cannot enter the folder '" + cwd + "'"
                             : e[0] == 2 ? std::string("cannot open /dev/null")
                             : e[0] == 3 ? "cannot write '" + stderr_path + "'"
                             : e[0] == 5 ? "cannot write '" + stdout_path + "'"
                                         : "cannot run '" + argv[0] + "'";
    error = what + ": " + std::strerror(e[1]);
    return -1;
  }
  return pid;
}

std::string describe_end(const std::string& name, int status) {
  if (WIFEXITED(status)) return "'" + name + "' exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "'" + name + "' was killed by signal " + std::to_string(WTERMSIG(status));
  return "'" + name + "' ended";
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd,
                          const std::string& stderr_path, const std::string& stdout_path) {
  ProcessResult r;
  int status = 0;
  const pid_t pid = spawn(argv, cwd, stderr_path, stdout_path, r.error, status);
  if (pid < 0) return r;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code != 0) r.error = describe_end(argv[0], status);
  } else {
    r.error = describe_end(argv[0], status);
  }
  return r;
}

ChildProcess::~ChildProcess() {
  stop();
}

Status ChildProcess::start(const std::vector<std::string>& argv, const std::string& cwd,
                           const std::string& stderr_path, const std::string& stdout_path) {
  stop();
  int status = 0;
  std::string error;
  pid_ = spawn(argv, cwd, stderr_path, stdout_path, error, status);
  name_ = argv.empty() ? std::string() : argv[0];
  ended_.clear();
  if (pid_ <= 0) return Status(Errc::unavailable, std::move(error));
  return Status::ok();
}

void ChildProcess::note_status(int status) {
  ended_ = describe_end(name_, status);
  pid_ = -1;
}

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) note_status(status);
  return pid_ > 0;
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0) kill(pid_, sig);
}

void ChildProcess::stop(double wait_s) {
  if (!running()) return;
  kill(pid_, SIGTERM);
  // Polls every 10 ms: waitpid has no timeout.
  for (double waited = 0; waited < wait_s && running(); waited += 0.01) usleep(10000);
  if (!running()) return;
  kill(pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  note_status(status);
}

}  // namespace cw::platform
