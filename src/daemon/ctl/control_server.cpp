#include "daemon/ctl/control_server.hpp"

#include <grp.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <system_error>
#include <utility>
#include <vector>

namespace stiction::ctl {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// Past this much unsent output a client is not read from until it catches up.
constexpr std::size_t kMaxPendingOutput = 256 * 1024;
// Bytes read from one client per wake-up, so one fast sender cannot starve the rest.
constexpr int kReadsPerWakeup = 16;
constexpr std::size_t kReadChunk = 4096;
// After accept() runs out of descriptors, stop accepting for this long.
constexpr std::chrono::milliseconds kAcceptPause{200};

std::string errno_text(int err) {
  char buf[256];
  // GNU strerror_r: returns the message, which may or may not be in buf.
  const char* s = strerror_r(err, buf, sizeof buf);
  return s ? std::string(s) : "error " + std::to_string(err);
}

void close_fd(int& fd, const std::function<void(std::string_view)>& log) noexcept {
  if (fd < 0) return;
  if (::close(fd) != 0 && log) {
    try {
      log("close(" + std::to_string(fd) + "): " + errno_text(errno));
    } catch (...) {
    }
  }
  fd = -1;
}

sockaddr_un make_address(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

gid_t lookup_group(const std::string& name, const std::string& where) {
  long size = ::sysconf(_SC_GETGR_R_SIZE_MAX);
  if (size <= 0) size = 16384;
  std::vector<char> buf(static_cast<std::size_t>(size));
  for (;;) {
    group grp{};
    group* result = nullptr;
    const int rc = ::getgrnam_r(name.c_str(), &grp, buf.data(), buf.size(), &result);
    if (rc == ERANGE && buf.size() < (1u << 20)) {
      buf.resize(buf.size() * 2);
      continue;
    }
    if (rc != 0)
      throw ControlServerError(where + ": cannot look up group \"" + name +
                               "\": " + errno_text(rc));
    if (!result) throw ControlServerError(where + ": group \"" + name + "\" does not exist");
    return grp.gr_gid;
  }
}

// Short form of an nlohmann parse error: drop the "[json.exception...] " tag
// and the line number (a request is always one line).
std::string parse_error_text(const char* what) {
  std::string s(what);
  if (s.rfind("[json.exception.", 0) == 0) {
    const auto close = s.find("] ");
    if (close != std::string::npos) s.erase(0, close + 2);
  }
  const std::string line1 = "at line 1, column";
  if (const auto p = s.find(line1); p != std::string::npos) s.replace(p, line1.size(), "at column");
  return s;
}

struct Client {
  int fd = -1;
  std::string in;
  std::string out;  // answers not yet sent, from out_sent on
  std::size_t out_sent = 0;
  Clock::time_point last_request;  // connect, or the last complete request
  Clock::time_point write_since;   // when `out` last became non-empty or progressed
  bool close_after_flush = false;  // no more reading; close once `out` is sent
};

}  // namespace

struct ControlServer::Impl {
  ControlServerOptions options;
  RequestHandler handler;
  int listen_fd = -1;
  int wake_fd = -1;
  dev_t socket_dev = 0;
  ino_t socket_ino = 0;
  std::thread thread;
  std::atomic<bool> stopping{false};
  std::atomic<bool> serving{false};
  std::mutex stop_mutex;
  bool stopped = false;

  std::atomic<std::uint64_t> n_connections{0};
  std::atomic<std::uint64_t> n_requests{0};
  std::atomic<std::uint64_t> n_rejected{0};
  std::atomic<std::uint64_t> n_dropped{0};
  std::atomic<std::uint64_t> n_open{0};

  std::vector<Client> clients;
  Clock::time_point accept_paused_until{};

  [[nodiscard]] std::string where() const { return "control socket " + options.socket_path; }

  void log(const std::string& text) noexcept {
    try {
      if (options.log)
        options.log(text);
      else
        std::fprintf(stderr, "%s: %s\n", where().c_str(), text.c_str());
    } catch (...) {
    }
  }

  // --- start-up ---------------------------------------------------------

  void remove_stale_socket() {
    const std::string& path = options.socket_path;
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno == ENOENT) return;
      throw ControlServerError(where() +
                               ": cannot inspect the existing file: " + errno_text(errno));
    }
    if (!S_ISSOCK(st.st_mode))
      throw ControlServerError(where() +
                               ": the path exists and is not a socket; refusing to replace it");
    // Does anybody listen there? A non-blocking connect answers at once.
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (probe < 0)
      throw ControlServerError(where() + ": socket() for the liveness probe: " + errno_text(errno));
    const sockaddr_un addr = make_address(path);
    const int rc = ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    const int err = rc == 0 ? 0 : errno;
    int p = probe;
    close_fd(p, options.log);
    if (rc == 0 || err == EAGAIN || err == EINPROGRESS)
      throw ControlServerError(where() +
                               ": another process is already listening there (is stictiond "
                               "already running?); refusing to start a second one");
    if (err != ECONNREFUSED)
      throw ControlServerError(
          where() + ": cannot check whether the existing socket is in use: " + errno_text(err));
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
      throw ControlServerError(where() +
                               ": cannot remove the stale socket file: " + errno_text(errno));
    log("removed a stale socket file nobody was listening on");
  }

  void open_socket() {
    const std::string& path = options.socket_path;
    if (path.empty()) throw ControlServerError("control socket: the socket path is empty");
    if (path.size() >= sizeof(sockaddr_un::sun_path))
      throw ControlServerError(where() + ": the path is " + std::to_string(path.size()) +
                               " bytes long; a Unix socket path has at most " +
                               std::to_string(sizeof(sockaddr_un::sun_path) - 1));
    if (path.find('\0') != std::string::npos)
      throw ControlServerError("control socket: the path contains a NUL byte");
    if (!handler) throw ControlServerError(where() + ": no request handler given");
    if (options.max_request_bytes == 0 || options.max_clients == 0)
      throw ControlServerError(where() + ": max_request_bytes and max_clients must be positive");

    const bool with_group = !options.group.empty();
    const gid_t gid = with_group ? lookup_group(options.group, where()) : 0;

    remove_stale_socket();

    listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd < 0) throw ControlServerError(where() + ": socket(): " + errno_text(errno));
    const sockaddr_un addr = make_address(path);
    if (::bind(listen_fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      const int err = errno;
      close_fd(listen_fd, options.log);
      std::string why = errno_text(err);
      if (err == ENOENT) {
        const auto slash = path.rfind('/');
        const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
        why = "the directory " + (dir.empty() ? std::string("/") : dir) +
              " does not exist (under systemd, RuntimeDirectory= creates it)";
      } else if (err == EADDRINUSE) {
        why = "another process created the socket at the same moment";
      } else if (err == EACCES || err == EROFS) {
        why += " (the daemon's user cannot create files in that directory)";
      }
      throw ControlServerError(where() + ": cannot create the socket: " + why);
    }
    // From here on the file is ours: remove it again on any failure.
    try {
      // The socket is not listening yet, so nobody can connect before the
      // group and mode below are in place.
      if (with_group && ::chown(path.c_str(), static_cast<uid_t>(-1), gid) != 0)
        throw ControlServerError(where() + ": cannot give the socket to group \"" + options.group +
                                 "\": " + errno_text(errno));
      if (::chmod(path.c_str(), options.mode) != 0)
        throw ControlServerError(where() + ": chmod(): " + errno_text(errno));
      struct stat st {};
      if (::stat(path.c_str(), &st) != 0)
        throw ControlServerError(where() + ": stat(): " + errno_text(errno));
      socket_dev = st.st_dev;
      socket_ino = st.st_ino;
      if (::listen(listen_fd, 16) != 0)
        throw ControlServerError(where() + ": listen(): " + errno_text(errno));
      wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
      if (wake_fd < 0) throw ControlServerError(where() + ": eventfd(): " + errno_text(errno));
    } catch (...) {
      close_fd(listen_fd, options.log);
      close_fd(wake_fd, options.log);
      if (::unlink(path.c_str()) != 0 && errno != ENOENT)
        log("cannot remove the socket file: " + errno_text(errno));
      throw;
    }
  }

  // --- the server thread --------------------------------------------------

  void run() noexcept {
    if (::pthread_setname_np(::pthread_self(), "stiction-ctl") != 0) {
      // Cosmetic only.
    }
    // Never real-time: the daemon may have raised the creating thread's policy.
    int policy = 0;
    sched_param param{};
    if (const int rc = ::pthread_getschedparam(::pthread_self(), &policy, &param); rc != 0) {
      log("pthread_getschedparam: " + errno_text(rc));
    } else if (policy != SCHED_OTHER) {
      param.sched_priority = 0;
      if (const int rc2 = ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &param); rc2 != 0)
        log("cannot drop the server thread to SCHED_OTHER: " + errno_text(rc2));
    }
    try {
      loop();
    } catch (const std::exception& e) {
      log(std::string("server thread stopped: ") + e.what());
    } catch (...) {
      log("server thread stopped by an unknown exception");
    }
    for (Client& c : clients) close_client(c);
    clients.clear();
    serving = false;
  }

  void loop() {
    std::vector<pollfd> fds;
    for (;;) {
      const Clock::time_point now = Clock::now();
      fds.clear();
      fds.push_back({wake_fd, POLLIN, 0});
      const bool accepting = now >= accept_paused_until;
      fds.push_back({listen_fd, static_cast<short>(accepting ? POLLIN : 0), 0});
      Clock::time_point next = now + std::chrono::hours(1);
      if (!accepting) next = std::min(next, accept_paused_until);
      for (const Client& c : clients) {
        short events = 0;
        if (!c.close_after_flush && c.out.size() - c.out_sent < kMaxPendingOutput) events |= POLLIN;
        if (!c.out.empty()) {
          events |= POLLOUT;
          next = std::min(next, c.write_since + options.write_timeout);
        } else {
          next = std::min(next, c.last_request + options.idle_timeout);
        }
        fds.push_back({c.fd, events, 0});
      }
      const auto wait = std::chrono::ceil<std::chrono::milliseconds>(next - now);
      const int timeout_ms =
          static_cast<int>(std::clamp<std::chrono::milliseconds::rep>(wait.count(), 0, 60'000));
      const int n = ::poll(fds.data(), fds.size(), timeout_ms);
      if (n < 0) {
        if (errno == EINTR) continue;
        log("poll(): " + errno_text(errno));
        ::usleep(100'000);
        continue;
      }
      if (fds[0].revents != 0) {
        std::uint64_t count = 0;
        if (::read(wake_fd, &count, sizeof count) < 0 && errno != EAGAIN)
          log("read(eventfd): " + errno_text(errno));
      }
      if (stopping.load()) return;

      // Clients first (their pollfd entries match `clients` one to one),
      // then new connections.
      const std::size_t existing = clients.size();
      for (std::size_t i = 0; i < existing; ++i) {
        Client& c = clients[i];
        const short re = fds[2 + i].revents;
        if (re == 0 || c.fd < 0) continue;
        try {
          if (re & POLLNVAL) {
            log("client descriptor became invalid");
            close_client(c);
            continue;
          }
          if (re & POLLOUT) flush(c);
          if (c.fd >= 0 && (re & (POLLIN | POLLHUP | POLLERR))) on_readable(c);
          // Hung up with everything read: whatever is still unsent cannot
          // be delivered (and POLLHUP would wake us up again and again).
          if (c.fd >= 0 && c.close_after_flush && (re & (POLLHUP | POLLERR))) {
            flush(c);
            close_client(c);
          }
        } catch (const std::exception& e) {
          log(std::string("dropping a client: ") + e.what());
          n_dropped++;
          close_client(c);
        }
      }
      if (fds[1].revents & POLLIN) accept_clients();
      expire(Clock::now());
      std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
      n_open = clients.size();
    }
  }

  void accept_clients() {
    for (;;) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        const int err = errno;
        if (err == EAGAIN || err == EWOULDBLOCK) return;
        if (err == EINTR || err == ECONNABORTED || err == EPROTO) continue;
        log("accept(): " + errno_text(err) + "; not accepting for " +
            std::to_string(kAcceptPause.count()) + " ms");
        accept_paused_until = Clock::now() + kAcceptPause;
        return;
      }
      n_connections++;
      const Clock::time_point now = Clock::now();
      if (clients.size() >= options.max_clients) {
        const std::string line =
            to_line(error_response("too many connections (" + std::to_string(options.max_clients) +
                                   " open); try again later"));
        if (::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
          // Best effort: the client goes away either way.
        }
        int f = fd;
        close_fd(f, options.log);
        n_dropped++;
        continue;
      }
      Client c;
      c.fd = fd;
      c.last_request = now;
      c.write_since = now;
      clients.push_back(std::move(c));
      n_open = clients.size();
    }
  }

  void on_readable(Client& c) {
    char buf[kReadChunk];
    for (int i = 0; i < kReadsPerWakeup && c.fd >= 0 && !c.close_after_flush; ++i) {
      const ssize_t r = ::recv(c.fd, buf, sizeof buf, 0);
      if (r > 0) {
        c.in.append(buf, static_cast<std::size_t>(r));
        process_lines(c);
        continue;
      }
      if (r == 0) {
        // The client closed its write side: answer what it sent (a last line
        // without its newline counts), then close.
        if (!c.in.empty() && !c.close_after_flush) {
          c.in.push_back('\n');
          process_lines(c);
        }
        c.close_after_flush = true;
        if (c.out.empty()) close_client(c);
        return;
      }
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK) return;
      if (err == EINTR) continue;
      // ECONNRESET and the like: the client is gone.
      close_client(c);
      return;
    }
  }

  void process_lines(Client& c) {
    std::size_t start = 0;
    while (!c.close_after_flush && c.fd >= 0) {
      const std::size_t nl = c.in.find('\n', start);
      if (nl == std::string::npos) break;
      std::string_view line(c.in.data() + start, nl - start);
      start = nl + 1;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.size() > options.max_request_bytes) {
        too_long(c);
        break;
      }
      if (line.find_first_not_of(" \t") == std::string_view::npos) continue;  // blank line
      answer(c, line);
    }
    if (c.close_after_flush || c.fd < 0) {
      c.in.clear();
      return;
    }
    c.in.erase(0, start);
    if (c.in.size() > options.max_request_bytes) too_long(c);
  }

  void too_long(Client& c) {
    n_requests++;
    n_rejected++;
    n_dropped++;
    c.close_after_flush = true;  // queue() closes the connection once this is sent
    queue(c, to_line(error_response("request longer than " +
                                    std::to_string(options.max_request_bytes) +
                                    " bytes; closing the connection")));
  }

  void answer(Client& c, std::string_view line) {
    n_requests++;
    c.last_request = Clock::now();
    json request;
    json response;
    try {
      request = json::parse(line);
    } catch (const json::exception& e) {
      n_rejected++;
      queue(c, to_line(error_response("malformed JSON: " + parse_error_text(e.what()))));
      return;
    }
    if (std::optional<std::string> error = validate_request(request)) {
      n_rejected++;
      response = error_response(*error);
    } else {
      try {
        response = handler(request);
        const auto ok = response.is_object() ? response.find("ok") : response.end();
        if (!response.is_object() || ok == response.end() || !ok->is_boolean())
          response = error_response(
              "internal error: the daemon's answer is not an object with a boolean \"ok\"");
      } catch (const std::exception& e) {
        response = error_response(std::string("internal error: ") + e.what());
      } catch (...) {
        response = error_response("internal error: unknown exception");
      }
    }
    if (request.is_object())
      if (const auto id = request.find("id"); id != request.end()) response["id"] = *id;
    queue(c, to_line(response));
  }

  void queue(Client& c, std::string line) {
    if (c.fd < 0) return;
    if (c.out.empty()) c.write_since = Clock::now();
    c.out += line;
    flush(c);
  }

  void flush(Client& c) {
    while (c.fd >= 0 && !c.out.empty()) {
      const ssize_t w = ::send(c.fd, c.out.data() + c.out_sent, c.out.size() - c.out_sent,
                               MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w > 0) {
        c.out_sent += static_cast<std::size_t>(w);
        if (c.out_sent == c.out.size()) {
          c.out.clear();
          c.out_sent = 0;
        }
        c.write_since = Clock::now();
        continue;
      }
      const int err = w < 0 ? errno : EAGAIN;
      if (err == EAGAIN || err == EWOULDBLOCK) {
        // Drop what was sent, now and then, so a client that never quite
        // catches up does not make the buffer grow for ever.
        if (c.out_sent >= kMaxPendingOutput) {
          c.out.erase(0, c.out_sent);
          c.out_sent = 0;
        }
        return;
      }
      if (err == EINTR) continue;
      close_client(c);  // EPIPE, ECONNRESET: the client is gone
      return;
    }
    if (c.fd >= 0 && c.out.empty() && c.close_after_flush) close_client(c);
  }

  void expire(Clock::time_point now) {
    for (Client& c : clients) {
      if (c.fd < 0) continue;
      if (!c.out.empty()) {
        if (now - c.write_since >= options.write_timeout) {
          log("dropping a client that has not read its answer for " +
              std::to_string(options.write_timeout.count()) + " ms");
          n_dropped++;
          close_client(c);
        }
      } else if (now - c.last_request >= options.idle_timeout) {
        const std::string line = to_line(error_response(
            "no complete request for " + std::to_string(options.idle_timeout.count()) +
            " ms; closing the connection"));
        if (::send(c.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
          // Best effort: the connection is closed either way.
        }
        n_dropped++;
        close_client(c);
      }
    }
  }

  // Closes the descriptor only; the buffers go when the entry is erased
  // (a caller up the stack may still be looking at them).
  void close_client(Client& c) noexcept { close_fd(c.fd, options.log); }

  // --- shut-down ----------------------------------------------------------

  void remove_socket_file() noexcept {
    const std::string& path = options.socket_path;
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno != ENOENT) log("cannot inspect the socket file on exit: " + errno_text(errno));
      return;
    }
    if (st.st_dev != socket_dev || st.st_ino != socket_ino) {
      log("the socket file was replaced by another process; leaving it");
      return;
    }
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
      log("cannot remove the socket file: " + errno_text(errno));
  }
};

ControlServer::ControlServer(ControlServerOptions options, RequestHandler handler)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->handler = std::move(handler);
  impl_->open_socket();
}

ControlServer::~ControlServer() {
  stop();
}

void ControlServer::start() {
  std::lock_guard lock(impl_->stop_mutex);
  if (impl_->stopped) throw ControlServerError(impl_->where() + ": start() after stop()");
  if (impl_->thread.joinable()) throw ControlServerError(impl_->where() + ": already started");
  // The thread inherits the signal mask: block everything while creating it
  // so the daemon's signals always go to its other threads.
  sigset_t all;
  sigset_t old;
  if (::sigfillset(&all) != 0)
    throw ControlServerError(impl_->where() + ": sigfillset(): " + errno_text(errno));
  if (const int rc = ::pthread_sigmask(SIG_BLOCK, &all, &old); rc != 0)
    throw ControlServerError(impl_->where() + ": pthread_sigmask(): " + errno_text(rc));
  std::string failure;
  impl_->serving = true;
  try {
    impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
  } catch (const std::system_error& e) {
    failure = e.what();
    impl_->serving = false;
  }
  if (const int rc = ::pthread_sigmask(SIG_SETMASK, &old, nullptr); rc != 0)
    impl_->log("pthread_sigmask() restoring the mask: " + errno_text(rc));
  if (!failure.empty())
    throw ControlServerError(impl_->where() + ": cannot start the server thread: " + failure);
}

void ControlServer::stop() noexcept {
  if (!impl_) return;
  std::lock_guard lock(impl_->stop_mutex);
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->stopping = true;
  if (impl_->thread.joinable()) {
    const std::uint64_t one = 1;
    if (::write(impl_->wake_fd, &one, sizeof one) != static_cast<ssize_t>(sizeof one))
      impl_->log("write(eventfd): " + errno_text(errno));
    try {
      impl_->thread.join();
    } catch (const std::system_error& e) {
      impl_->log(std::string("cannot join the server thread: ") + e.what());
    }
  }
  for (Client& c : impl_->clients) impl_->close_client(c);
  impl_->clients.clear();
  impl_->n_open = 0;
  close_fd(impl_->listen_fd, impl_->options.log);
  close_fd(impl_->wake_fd, impl_->options.log);
  impl_->remove_socket_file();
}

const std::string& ControlServer::socket_path() const noexcept {
  return impl_->options.socket_path;
}

bool ControlServer::running() const noexcept {
  return impl_->serving.load();
}

ControlServerStats ControlServer::stats() const noexcept {
  return ControlServerStats{impl_->n_connections.load(), impl_->n_requests.load(),
                            impl_->n_rejected.load(), impl_->n_dropped.load(),
                            impl_->n_open.load()};
}

}  // namespace stiction::ctl
