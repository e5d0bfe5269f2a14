// Start programs from tests: argv, extra environment, output to files, timeouts.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace stiction::test {

/// A child process whose stdout and stderr go to files in a temp folder.
class Child {
 public:
  /// Starts argv[0] (a path) with `env` ("NAME=VALUE") added to this
  /// process's environment, replacing a variable of the same name. A
  /// stictiond given no `daemon.state_dir=` argument gets `--set
  /// daemon.state_dir=` a folder of its own (never the installed daemon's).
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});
  ~Child();  ///< SIGKILLs a child still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  void signal(int sig) const;
  /// Waits up to timeout_s; returns the exit status (128 + signal if killed by
  /// one), or -1 on timeout (the child is left running).
  int wait(double timeout_s);
  [[nodiscard]] bool running();
  [[nodiscard]] std::string out() const;
  [[nodiscard]] std::string err() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  std::string dir_;
};

struct RunResult {
  int status;  ///< exit status, 128 + signal, or -1 on timeout
  std::string out, err;
};

/// Run to completion (killing it after timeout_s).
RunResult run(const std::vector<std::string>& argv, double timeout_s = 60,
              const std::vector<std::string>& env = {});

/// A fresh empty folder under the test temp dir.
std::string temp_dir(const std::string& prefix);
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);

}  // namespace stiction::test
