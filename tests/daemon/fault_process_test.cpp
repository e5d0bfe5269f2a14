// The fault rows of docs/fault-matrix.md that need stictiond as a process:
// SIGTERM while in FAILSAFE, a SIGHUP storm over a file that is broken half of
// the time, 1000 control-socket connections (and a client that stalls on half
// a line), the wall clock set back and forward by an hour, an IIO device that
// vanishes (ENODEV) and comes back. Faults the kernel would not produce on
// demand are injected with an LD_PRELOAD shim (tests/support/fault_inject.cpp).
//
// These run against the real clock on a shared machine (label timing: one at
// a time, retried): logic is checked exactly (log lines, counters, the OP
// written), rates with generous bounds.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "ctl/control_client.hpp"
#include "notify_socket.hpp"
#include "support/analog_support.hpp"
#include "support/subprocess.hpp"

namespace stiction {
namespace {

using nlohmann::json;
using test::Child;
using test::read_file;
using test::temp_dir;
using test::write_file;

const std::string kDaemon = STICTIOND_BIN;
const std::string kPlant = STICTION_IIO_PLANT_BIN;
const std::string kShim = STICTION_FAULT_INJECT;

double now_s() {
  return test::NotifySocket::now();
}

/// The environment that preloads the shim with `vars`. ASan insists on being
/// first in the library list; the shim (never instrumented) may come first.
std::vector<std::string> shim_env(std::vector<std::string> vars, const std::string& report) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  vars.push_back("LD_PRELOAD=" + kShim);
  vars.push_back("ASAN_OPTIONS=" + std::string(asan ? asan : "") + (asan && *asan ? ":" : "") +
                 "verify_asan_link_order=0");
  vars.push_back("STICTION_FI_REPORT=" + report);
  return vars;
}

/// "name N" lines of the shim's report -> N (-1 if absent).
long report_value(const std::string& report, const std::string& name) {
  const auto p = report.find(name + " ");
  return p == std::string::npos ? -1 : std::stol(report.substr(p + name.size() + 1));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = 0; (p = text.find(what, p)) != std::string::npos; p += what.size()) ++n;
  return n;
}

/// Lines of `text` containing `what`, but not the rate limiter's summaries
/// ("suppressed N similar messages (last: ...)"), which quote it.
std::size_t count_lines(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t b = 0; b < text.size();) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    const std::string_view line(text.data() + b, e - b);
    n += line.find(what) != std::string_view::npos &&
         line.find("similar message") == std::string_view::npos;
    b = e + 1;
  }
  return n;
}

/// A client connection once the daemon's socket answers (null if it never did).
std::unique_ptr<ctl::ControlClient> connect(const std::string& socket, Child& daemon) {
  for (int k = 0; k < 1000 && daemon.running(); ++k) {
    try {
      return std::make_unique<ctl::ControlClient>(socket, std::chrono::milliseconds(2000));
    } catch (const ctl::ControlClientError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return nullptr;
}

/// A status answer (null if none came): retried while the daemon refuses the
/// connection (it may still be closing others: max_clients).
json status_of(const std::string& socket, Child& daemon) {
  for (int k = 0; k < 50; ++k) {
    auto c = connect(socket, daemon);
    if (!c) return json();
    try {
      json s = c->request({{"cmd", "status"}});
      if (s.value("ok", false)) return s;
    } catch (const ctl::ControlClientError&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return json();
}

const std::string kSimLoop =
    "[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 1.74\n[loop.a.plant]\nstep = 0.001\n";

// --- SIGTERM while in FAILSAFE ------------------------------------------------

struct ShutdownCase {
  const char* name;
  const char* shutdown;  // [loop.a] shutdown
  double expected_op;    // what the valve is left at
};

class SigtermInFailsafe : public ::testing::TestWithParam<ShutdownCase> {};

// The PV fails for good at scan 20 ([failsafe] action = fixed: OP 30). SIGTERM
// then: the scan in progress finishes, the configured shutdown OP is written
// (shutdown = value: 12.5; hold: the last OP, the fail-safe 30) and it exits 0.
TEST_P(SigtermInFailsafe, WritesTheShutdownOpAndExitsZero) {
  const ShutdownCase c = GetParam();
  const std::string dir = temp_dir("term-fs");
  const std::string socket = dir + "/s.sock";
  write_file(dir + "/d.ini",
             "[daemon]\nperiod = 0.01\n[loop.a]\nmode = pi\nshutdown = " + std::string(c.shutdown) +
                 "\nshutdown_op = 12.5\n[loop.a.failsafe]\naction = fixed\nop = 30\n"
                 "[loop.a.plant]\nstep = 0.001\n[loop.a.sim]\nfault = io_error\n"
                 "fault_start = 20\nfault_scans = 1000000000000\n");
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", socket, "--status-json",
           dir + "/status.json"});
  std::string state;
  for (int k = 0; k < 200 && state != "FAILSAFE"; ++k) {
    const json s = status_of(socket, d);
    ASSERT_FALSE(s.is_null()) << d.err();
    state = s.at("loops").at(0).at("state").get<std::string>();
    if (state != "FAILSAFE") std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(state, "FAILSAFE");
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(20), 0) << d.err();
  const json loop = json::parse(read_file(dir + "/status.json")).at("loops").at(0);
  EXPECT_EQ(loop.at("state"), "FAILSAFE");
  EXPECT_TRUE(loop.at("faults").at("active").get<bool>());
  EXPECT_EQ(loop.at("op").get<double>(), c.expected_op);
  // One write per scan, then the shutdown OP: nothing skipped, nothing after.
  EXPECT_EQ(loop.at("counters").at("writes").get<long>(), loop.at("scan").get<long>() + 1);
  const std::string err = d.err();
  EXPECT_EQ(count(err, "loop a: FAILSAFE: backend (backend io-error, pv nan)"), 1u) << err;
  EXPECT_NE(err.find("SIGTERM: finishing the scan, writing shutdown OPs"), std::string::npos);
  EXPECT_EQ(err.find("shutdown OP failed"), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(Shutdown, SigtermInFailsafe,
                         ::testing::Values(ShutdownCase{"value", "value", 12.5},
                                           ShutdownCase{"hold", "hold", 30.0}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// --- SIGHUP storm ---------------------------------------------------------------

// 100 SIGHUPs a second for 3 s while the file alternates between a valid
// tuning and one with kc = -1 (every 10 signals). Each reload is applied
// through the scan thread's queue or refused with the file, line and reason;
// the scan goes on at its period; the log stays bounded (rate-limited per
// message, with the count of what was suppressed written, at exit too); the
// daemon still answers and stops cleanly.
TEST(FaultProcess, SighupStormWithABrokenFileKeepsScanningAndExplainsEveryRefusal) {
  const std::string dir = temp_dir("storm");
  const std::string cfg = dir + "/d.ini";
  const std::string socket = dir + "/s.sock";
  const auto config = [&](const std::string& kc) {  // whole files only: write, then rename
    write_file(cfg + ".new",
               "[daemon]\nperiod = 0.01\n[loop.a]\nmode = proposed+knocker\n"
               "[loop.a.knocker]\nhk = 0.5\ntau = 0.2\n[loop.a.pi]\nkc = " +
                   kc + "\n[loop.a.plant]\nstep = 0.001\n");
    ASSERT_EQ(std::rename((cfg + ".new").c_str(), cfg.c_str()), 0);
  };
  config("1.74");
  Child d({kDaemon, "--config", cfg, "--socket", socket, "--status-json", dir + "/status.json"});
  ASSERT_FALSE(status_of(socket, d).is_null()) << d.err();  // up and answering
  // The two snapshots fall within [t0, t1]: t0 before the first request, t1
  // after the second reply (t0 taken after the reply let a slow reply, under
  // qemu-user, count scans from before t0).
  const double t0 = now_s();
  const json before = status_of(socket, d);
  ASSERT_FALSE(before.is_null()) << d.err();
  const long scans0 = before.at("daemon").at("scans").get<long>();
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) config(i % 20 == 0 ? "-1" : (i % 40 == 10 ? "2.0" : "1.74"));
    d.signal(SIGHUP);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const json after = status_of(socket, d);
  const double t1 = now_s();
  ASSERT_FALSE(after.is_null()) << "no answer after the storm: " << d.err();
  const long scans = after.at("daemon").at("scans").get<long>() - scans0;
  const double expected = (t1 - t0) / 0.01;
  RecordProperty("scans", std::to_string(scans));
  RecordProperty("expected", std::to_string(expected));
  EXPECT_LE(static_cast<double>(scans), expected + 2);  // never faster than the period
  EXPECT_GT(static_cast<double>(scans), 0.5 * expected) << "the scan stalled in the storm";
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(20), 0) << d.err();
  const std::string err = d.err();
  const std::size_t refused = count_lines(
      err, "reload refused, old configuration kept: " + cfg + ":9: [loop.a.pi] kc = \"-1\"");
  const std::size_t retuned = count_lines(err, "reload: " + cfg + ": 1 loop(s) retuned");
  std::cout << "storm: " << scans << " scans of " << expected << " expected; " << refused
            << " refusal lines, " << retuned << " retune lines, " << count(err, "suppressed ")
            << " suppression summaries; " << count(err, "\n") << " log lines in all\n";
  EXPECT_GE(refused, 1u) << err.substr(0, 3000);
  EXPECT_GE(retuned, 1u) << err.substr(0, 3000);
  // At most 10 lines of a kind per 10 s; the rest are counted in one line.
  EXPECT_LE(refused, 10u);
  EXPECT_LT(count(err, "\n"), 120u) << "the log is not bounded";
  if (refused == 10u) {
    EXPECT_NE(err.find("similar message"), std::string::npos) << err;
    EXPECT_NE(err.find("(last: reload refused, old configuration kept: "), std::string::npos)
        << err;
  }
  EXPECT_EQ(err.find("did not take the new tuning"), std::string::npos) << err;
}

// --- 1000 control-socket connections ------------------------------------------

int connect_unix(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// One line from fd ("" on timeout or EOF before a line end).
std::string read_line(int fd) {
  std::string line;
  char c = 0;
  while (::recv(fd, &c, 1, 0) == 1) {
    if (c == '\n') return line;
    line += c;
  }
  return "";
}

// max_clients = 32. Connection 0 sends half a line and stalls; 1-31 are
// served; 32-999 get the refusal and are closed by the daemon. The scan is
// not disturbed, and the daemon answers normally once they are gone.
TEST(FaultProcess, ThousandControlConnectionsAndAStalledClient) {
  rlimit lim{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &lim), 0);
  if (lim.rlim_cur < 1100) {
    if (lim.rlim_max < 1100) GTEST_SKIP() << "RLIMIT_NOFILE hard limit " << lim.rlim_max;
    lim.rlim_cur = lim.rlim_max < 4096 ? lim.rlim_max : 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &lim), 0);
  }
  const std::string dir = temp_dir("conns");
  const std::string socket = dir + "/s.sock";
  write_file(dir + "/d.ini", "[daemon]\nperiod = 0.02\n" + kSimLoop);
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", socket, "--status-json",
           dir + "/status.json"});
  ASSERT_FALSE(status_of(socket, d).is_null()) << d.err();  // up and answering
  // The two snapshots fall within [t0, t1]: t0 before the first request, t1
  // after the second reply (t0 taken after the reply let a slow reply, under
  // qemu-user, count scans from before t0).
  const double t0 = now_s();
  const json before = status_of(socket, d);
  ASSERT_FALSE(before.is_null()) << d.err();
  const long scans0 = before.at("daemon").at("scans").get<long>();
  // Let the server see that connection close before counting to 32.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  std::vector<int> fds;
  for (int i = 0; i < 1000; ++i) {
    const int fd = connect_unix(socket);
    ASSERT_GE(fd, 0) << "connection " << i << ": " << std::strerror(errno);
    fds.push_back(fd);
    if (i == 0) {
      const std::string half = R"({"cmd":"sta)";
      ASSERT_EQ(::send(fd, half.data(), half.size(), MSG_NOSIGNAL),
                static_cast<ssize_t>(half.size()));
    }
  }
  int refused = 0, other = 0;
  for (int i = 32; i < 1000; ++i) {
    const std::string line = read_line(fds[static_cast<std::size_t>(i)]);
    const json r = json::parse(line, nullptr, false);
    if (!r.is_discarded() && r.value("ok", true) == false &&
        r.value("error", "") == "too many connections (32 open); try again later")
      ++refused;
    else
      ++other;
    char c = 0;
    EXPECT_EQ(::recv(fds[static_cast<std::size_t>(i)], &c, 1, 0), 0) << "closed after the answer";
  }
  EXPECT_EQ(refused, 968);
  EXPECT_EQ(other, 0);
  int served = 0;
  const std::string request = "{\"cmd\":\"status\"}\n";
  for (int i = 1; i < 32; ++i) {
    const int fd = fds[static_cast<std::size_t>(i)];
    ASSERT_EQ(::send(fd, request.data(), request.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(request.size()));
    const json r = json::parse(read_line(fd), nullptr, false);
    served += !r.is_discarded() && r.value("ok", false) && r.contains("loops");
  }
  EXPECT_EQ(served, 31);
  for (int fd : fds) ::close(fd);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  // Afterwards: answered as ever, and the scan kept its period throughout.
  const json after = status_of(socket, d);
  const double t1 = now_s();
  ASSERT_FALSE(after.is_null()) << d.err();
  const long scans = after.at("daemon").at("scans").get<long>() - scans0;
  const double expected = (t1 - t0) / 0.02;
  std::cout << "1000 connections: " << scans << " scans of " << expected << " expected, "
            << after.at("daemon").at("overruns").get<long>() -
                   before.at("daemon").at("overruns").get<long>()
            << " overruns meanwhile\n";
  EXPECT_LE(static_cast<double>(scans), expected + 2);
  EXPECT_GT(static_cast<double>(scans), 0.5 * expected);
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(20), 0) << d.err();
}

// --- a stalled scan ---------------------------------------------------------------

// The scan thread hangs for 0.5 s (the test hook a hung backend stands for;
// the watchdog's side: StictiondProcess.NotifiesReadyAndFeedsTheWatchdogOnlyWhileScanning).
// The deadlines it slept through are skipped, counted and logged; it goes on.
TEST(FaultProcess, StalledScanSkipsCountsAndLogsTheDeadlines) {
  const std::string dir = temp_dir("stall");
  const std::string socket = dir + "/s.sock";
  write_file(dir + "/d.ini", "[daemon]\nperiod = 0.02\n" + kSimLoop);
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", socket},
          {"STICTIOND_TEST_HOOKS=1", "STICTIOND_TEST_STALL_MS=500"});
  const json before = status_of(socket, d);
  ASSERT_FALSE(before.is_null()) << d.err();
  d.signal(SIGUSR1);
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  const json after = status_of(socket, d);
  ASSERT_FALSE(after.is_null()) << d.err();
  const auto delta = [&](const char* k) {
    return after.at("daemon").at(k).get<long>() - before.at("daemon").at(k).get<long>();
  };
  EXPECT_GE(delta("overruns"), 1);
  EXPECT_GE(delta("missed"), 20) << "0.5 s of 20 ms deadlines: about 25";
  EXPECT_GT(delta("scans"), 0) << "the scan went on after the stall";
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(20), 0) << d.err();
  const std::string err = d.err();
  EXPECT_NE(err.find("test hook: stalling the scan thread for 500 ms"), std::string::npos) << err;
  long skipped = 0;
  for (std::size_t p = 0; (p = err.find("scan overrun: ", p)) != std::string::npos; ++p)
    skipped = std::max(skipped, std::stol(err.substr(p + 14)));
  EXPECT_GE(skipped, 20) << err;
  EXPECT_NE(err.find(" deadline(s) skipped"), std::string::npos) << err;
}

// --- the wall clock set back or forward by an hour ----------------------------

class WallClockJump : public ::testing::TestWithParam<int> {};

// CLOCK_REALTIME (and gettimeofday, time) jumps by an hour 1.5 s into a 4.5 s
// run at 20 ms scans, with the systemd watchdog on (WatchdogSec = 0.4 s). The
// scan keeps its period (CLOCK_MONOTONIC deadlines), uptime is monotonic, the
// watchdog keeps pinging every 0.2 s: nothing the daemon does depends on the
// wall clock.
TEST_P(WallClockJump, ScanWatchdogAndUptimeIgnoreIt) {
  const int jump = GetParam();
  const std::string dir = temp_dir("clock");
  const std::string socket = dir + "/s.sock";
  write_file(dir + "/d.ini", "[daemon]\nperiod = 0.02\n" + kSimLoop);
  test::NotifySocket ns(dir + "/notify.sock");
  const double t0 = now_s();
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", socket, "--status-json",
           dir + "/status.json", "--duration", "4.5"},
          shim_env({"STICTION_FI_REALTIME_JUMP_S=" + std::to_string(jump),
                    "STICTION_FI_REALTIME_AT_S=1.5", "NOTIFY_SOCKET=" + dir + "/notify.sock",
                    "WATCHDOG_USEC=400000"},
                   dir + "/shim.txt"));
  const auto messages = ns.collect(5.5);
  ASSERT_EQ(d.wait(30), 0) << d.err();
  const double t1 = now_s();
  const std::string report = read_file(dir + "/shim.txt");
  ASSERT_FALSE(report.empty()) << "the shim did not load: " << d.err();
  std::vector<double> pings;
  double ready = 0;
  for (const auto& [t, m] : messages) {
    if (m.find("READY=1") != std::string::npos && ready == 0) ready = t;
    if (m.find("WATCHDOG=1") != std::string::npos) pings.push_back(t);
  }
  ASSERT_GT(ready, 0) << d.err();
  // Pings before and after the jump (at t0 + 1.5 s), none more than 0.35 s apart.
  ASSERT_GE(pings.size(), 10u);
  double worst = 0;
  for (std::size_t i = 1; i < pings.size(); ++i) worst = std::max(worst, pings[i] - pings[i - 1]);
  EXPECT_LT(worst, 0.35 + 0.25) << "a watchdog ping was late";  // + a loaded machine's wake-up
  EXPECT_GT(pings.back(), t0 + 3.0) << "pings stopped after the jump";
  const json status = json::parse(read_file(dir + "/status.json"));
  const json& daemon = status.at("daemon");
  const long scans = daemon.at("scans").get<long>();
  const double uptime = daemon.at("uptime_s").get<double>();
  std::cout << "wall clock " << (jump > 0 ? "+" : "") << jump << " s: " << scans
            << " scans (--duration 4.5 s: 224 deadlines), uptime " << uptime << " s, "
            << daemon.at("overruns").get<long>() << " overruns, longest ping gap " << worst
            << " s; shim: " << report;
  // --duration 4.5 s: deadlines 1..224 (run or skipped after an overrun).
  EXPECT_LE(scans + daemon.at("missed").get<long>(), 224);
  EXPECT_GE(scans + daemon.at("missed").get<long>(), 215);
  EXPECT_LT(t1 - t0, 4.5 + 3.0) << "the run took longer than its deadlines";
  EXPECT_GT(uptime, 4.0);
  EXPECT_LT(uptime, t1 - t0);  // monotonic: never an hour off
  const long loop_scans = status.at("loops").at(0).at("scan").get<long>();
  EXPECT_EQ(loop_scans, scans);
  // The shim changes only what the process reads; a real step would also move
  // every wait and timer on CLOCK_REALTIME. There are none: all the daemon's
  // sleeps and timeouts are on CLOCK_MONOTONIC, so a real step cannot matter.
  EXPECT_EQ(report_value(report, "realtime_waits"), 0) << report;
  // What does read the wall clock (nothing on the sim backend) saw the jump.
  EXPECT_GE(report_value(report, "realtime_reads"), 0) << "no count in the report: " << report;
  if (report_value(report, "realtime_reads") > 0) {
    EXPECT_EQ(report_value(report, "realtime_jumped"), 1) << report;
  }
}

INSTANTIATE_TEST_SUITE_P(OneHour, WallClockJump, ::testing::Values(-3600, 3600),
                         [](const auto& param_info) {
                           return std::string(param_info.param < 0 ? "Back" : "Forward");
                         });

// --- an IIO device that vanishes and returns ----------------------------------

// stictiond on the analog backend against stiction-iio-plant. From 2.5 s to
// 4 s after start every pread/pwrite of the device's attributes fails with
// ENODEV and open() of them with ENOENT, as a real sysfs device removed and
// re-added: FAILSAFE with the reason, one line each for the fault and the
// output, bounded re-open attempts ([loop.NAME.analog] reopen = 1 s: 50
// scans), recovery without a restart.
TEST(FaultProcess, IioDeviceVanishesAndReturns) {
  const std::string dir = temp_dir("iio-gone");
  const std::string config = test::closed_loop_config(dir);
  const std::string socket = dir + "/control.sock";
  Child plant({kPlant, "--root", dir + "/iio", "--create", "--speed", "5", "--period", "0.01",
               "--seed", "1", "--duration", "200", "--ready", dir + "/ready"});
  for (int k = 0; k < 1000 && ::access((dir + "/ready").c_str(), F_OK) != 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::access((dir + "/ready").c_str(), F_OK), 0) << plant.err();
  Child d({kDaemon, "--config", config, "--duration", "6.5", "--status-json", dir + "/status.json"},
          shim_env({"STICTION_FI_PREAD_ERRNO=ENODEV", "STICTION_FI_PREAD_PATH=/iio/iio:device0/",
                    "STICTION_FI_PREAD_FROM_S=2.5", "STICTION_FI_PREAD_UNTIL_S=4"},
                   dir + "/shim.txt"));
  std::vector<std::string> states;
  bool saw_failsafe = false;
  {
    auto client = connect(socket, d);
    ASSERT_TRUE(client) << d.err();
    while (d.running()) {
      try {
        const json s = client->request({{"cmd", "status"}});
        const std::string st = s.at("loops").at(0).at("state").get<std::string>();
        saw_failsafe |= st == "FAILSAFE";
        if (states.empty() || states.back() != st) states.push_back(st);
      } catch (const ctl::ControlClientError&) {
        break;  // stopping
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_EQ(d.wait(30), 0) << d.err();
  plant.signal(SIGTERM);
  EXPECT_EQ(plant.wait(20), 0) << plant.err();
  const std::string report = read_file(dir + "/shim.txt");
  const std::string err = d.err();
  std::string path;
  for (const auto& s : states) path += s + " ";
  std::cout << "states: " << path << "\nshim: " << report;
  EXPECT_TRUE(saw_failsafe) << path;
  EXPECT_GE(report_value(report, "pread_failed"), 1);
  EXPECT_GE(report_value(report, "open_failed"), 1) << "no re-open attempt in the window";
  const json loop = json::parse(read_file(dir + "/status.json")).at("loops").at(0);
  const json& c = loop.at("counters");
  EXPECT_EQ(c.at("device_losses").get<long>(), 1) << c.dump();
  EXPECT_EQ(c.at("reopens").get<long>(), 1) << c.dump();
  EXPECT_NE(loop.at("state"), "FAILSAFE");
  EXPECT_FALSE(loop.at("faults").at("active").get<bool>());
  EXPECT_EQ(loop.at("faults").at("count").get<long>(), 1);
  EXPECT_EQ(count(err, "loop fv101: FAILSAFE: backend (backend io-error, pv nan)"), 1u) << err;
  EXPECT_EQ(count(err, "loop fv101: writing OP failed (io-error)"), 1u) << err;
  EXPECT_EQ(count(err, "loop fv101: PV valid again ("), 1u) << err;
  EXPECT_EQ(count(err, "loop fv101: writing OP works again"), 1u) << err;
}

}  // namespace
}  // namespace stiction
