#include "support/subprocess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

extern char** environ;

namespace stiction::test {

std::string temp_dir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/" + prefix + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!mkdtemp(buf.data()))
    throw std::runtime_error("mkdtemp failed: " + std::string(strerror(errno)));
  return buf.data();
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

namespace {

// A stictiond a test starts must not read or write the retained state of a
// daemon installed on the same box (state_dir defaults to /var/lib/stictiond):
// unless the test names a state_dir itself, it gets one in the child's folder,
// which goes with the Child. Tests of warm restarts across two processes name
// theirs.
std::vector<std::string> with_own_state_dir(std::vector<std::string> argv, const std::string& dir) {
  if (argv.empty() || std::filesystem::path(argv[0]).filename() != "stictiond") return argv;
  for (const std::string& a : argv)
    if (a.rfind("daemon.state_dir=", 0) == 0) return argv;
  const std::string state = dir + "/state";
  std::filesystem::create_directory(state);
  argv.insert(argv.begin() + 1, {"--set", "daemon.state_dir=" + state});
  return argv;
}

}  // namespace

Child::Child(const std::vector<std::string>& argv_in, const std::vector<std::string>& env)
    : dir_(temp_dir("child")) {
  const std::vector<std::string> argv = with_own_state_dir(argv_in, dir_);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, (dir_ + "/out").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir_ + "/err").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  // `env` replaces a variable of the same name (getenv() would find the first).
  const auto name_of = [](std::string_view e) { return e.substr(0, e.find('=') + 1); };
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    bool replaced = false;
    for (const std::string& x : env) replaced = replaced || name_of(x) == name_of(*e);
    if (!replaced) envs.emplace_back(*e);
  }
  for (const std::string& e : env) envs.push_back(e);
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : envs) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);
  const int rc = posix_spawn(&pid_, argv.at(0).c_str(), &fa, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("posix_spawn " + argv[0] + ": " + strerror(rc));
}

Child::~Child() {
  if (pid_ > 0 && status_ < 0) {
    ::kill(pid_, SIGKILL);
    (void)wait(5);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void Child::signal(int sig) const {
  if (pid_ > 0) ::kill(pid_, sig);
}

int Child::wait(double timeout_s) {
  if (status_ >= 0) return status_;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (std::chrono::steady_clock::now() > end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool Child::running() {
  return wait(0) < 0;
}

std::string Child::out() const {
  return read_file(dir_ + "/out");
}
std::string Child::err() const {
  return read_file(dir_ + "/err");
}

RunResult run(const std::vector<std::string>& argv, double timeout_s,
              const std::vector<std::string>& env) {
  Child c(argv, env);
  int status = c.wait(timeout_s);
  if (status < 0) {
    c.signal(SIGKILL);
    (void)c.wait(5);
  }
  return RunResult{status, c.out(), c.err()};
}

}  // namespace stiction::test
