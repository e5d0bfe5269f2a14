// stictiond as a process: configuration errors, the sim backend against
// stiction-sim, systemd notification and the watchdog, signals, stictionctl.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "config/daemon_config.hpp"
#include "hal/sim/sim_backend.hpp"
#include "notify_socket.hpp"
#include "sim/runner/scenario.hpp"
#include "support/subprocess.hpp"

namespace stiction {
namespace {

using test::Child;
using test::NotifySocket;
using test::read_file;
using test::run;
using test::temp_dir;
using test::write_file;

const std::string kDaemon = STICTIOND_BIN;
const std::string kCtl = STICTIONCTL_BIN;
const std::string kShipped = std::string(STICTION_SOURCE_DIR) + "/config/stictiond.ini";

struct BadConfig {
  const char* name;
  std::string text;
  int line;  // expected in the message; 0: the file itself
};

// test::Child gives a stictiond that names no state_dir one of its own, so a
// test run on a box with the package installed never warm-starts from, or
// overwrites, the installed daemon's /var/lib/stictiond; one that names its
// own keeps it.
TEST(StictiondProcess, ATestDaemonNeverUsesTheInstalledStateDir) {
  const std::string dir = temp_dir("own-state");
  const auto r =
      run({kDaemon, "--config", kShipped, "--socket", dir + "/s.sock", "--duration", "0.3"}, 30);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("/var/lib/stictiond"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/state/fv101.state"), std::string::npos) << r.err;
  const auto named = run({kDaemon, "--config", kShipped, "--socket", dir + "/s.sock", "--duration",
                          "0.3", "--set", "daemon.state_dir=" + dir},
                         30);
  ASSERT_EQ(named.status, 0) << named.err;
  EXPECT_NE(named.err.find("retained state in " + dir + ":"), std::string::npos) << named.err;
}

TEST(StictiondProcess, EveryBadConfigExitsNonZeroWithFileAndLine) {
  const std::string dir = temp_dir("bad");
  std::string garbage = "[loop.a]\n";
  for (int i = 0; i < 512; ++i) garbage += static_cast<char>((i * 131 + 7) & 0xff);
  const std::vector<BadConfig> cases{
      {"unknown_section", "[loop.a]\n[pump]\n", 2},
      {"unknown_key", "[loop.a]\n[loop.a.pi]\nkp = 1\n", 3},
      {"duplicate_key", "[loop.a]\n[loop.a.pi]\nkc = 1\nkc = 2\n", 4},
      {"non_numeric", "[loop.a]\n[loop.a.pi]\nkc = fast\n", 3},
      {"out_of_range", "[daemon]\nperiod = 0.0001\n[loop.a]\n", 2},
      {"hk_not_multiple",
       "[daemon]\nperiod = 0.1\n[loop.a]\n[loop.a.knocker]\nhk = 0.45\ntau = 0.15\n", 5},
      {"empty", "", 1},
      {"long_line", "[loop.a]\ndescription = " + std::string(10 * 1024, 'x') + "\n", 2},
      {"binary_garbage", garbage, 2},
  };
  for (const BadConfig& c : cases) {
    const std::string path = dir + "/" + c.name + ".ini";
    write_file(path, c.text);
    for (const char* flag : {"--check-config", "--config"}) {
      const auto r = run({kDaemon, flag, path, "--socket", dir + "/s.sock", "--duration", "1"}, 30);
      EXPECT_EQ(r.status, 2) << c.name << " " << flag << ": " << r.err;
      EXPECT_NE(r.err.find(path + ":" + std::to_string(c.line) + ":"), std::string::npos)
          << c.name << " " << flag << ": " << r.err;
      EXPECT_LT(r.err.size(), 4000u) << c.name;  // no flood, whatever the input
    }
  }
  const auto missing = run({kDaemon, "--check-config", dir + "/nope.ini"}, 30);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find(dir + "/nope.ini: a readable file (No such file or directory)"),
            std::string::npos)
      << missing.err;
  const auto ok = run({kDaemon, "--check-config", kShipped}, 30);
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// The shipped configuration, --sim-speed 20 --duration 20: 400 s of plant
// time. The sim backend steps the same plant as stiction-sim, once per scan,
// so over the same number of scans the two must agree to rounding.
TEST(StictiondProcess, SimBackendMatchesStictionSimAndReachesHold) {
  const std::string dir = temp_dir("match");
  const auto r = run({kDaemon, "--config", kShipped, "--socket", dir + "/s.sock", "--sim-speed",
                      "20", "--duration", "20", "--status-json", dir + "/status.json"},
                     60);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto status = nlohmann::json::parse(read_file(dir + "/status.json"));
  const auto& loop = status.at("loops").at(0);
  const long scans = loop.at("scan").get<long>();
  EXPECT_GT(scans, 3900);  // a few deadlines may be skipped on a loaded machine
  EXPECT_GT(loop.at("hold_time_s").get<double>(), 0.0);

  const config::DaemonConfig c = config::load_daemon_config(kShipped);
  const config::LoopConfig& lc = c.loops.at(0);
  runner::Scenario s;
  s.label = "fv101";
  s.ts = c.daemon.period;
  s.duration = static_cast<double>(scans) * c.daemon.period;
  s.modes = {{0.0, lc.settings.mode, false}};
  s.sp = {{0.0, lc.settings.sp}};
  s.load = {{0.0, 0.0}};
  s.windows = {{"all", 0.0, s.duration + 1}};
  s.loop = lc.params;
  // The plant exactly as the daemon's configuration built it.
  s.plant = std::get<config::SimBackendConfig>(lc.backend).params(c.daemon.period).plant;
  const runner::RunResult sim = runner::run_scenario(s);
  const double iae = loop.at("iae").get<double>();
  const double vr = loop.at("vr").get<double>();
  RecordProperty("daemon_iae", std::to_string(iae));
  RecordProperty("sim_iae", std::to_string(sim.total.iae));
  RecordProperty("daemon_vr", std::to_string(vr));
  RecordProperty("sim_vr", std::to_string(sim.total.vr));
  EXPECT_NEAR(iae, sim.total.iae, 0.05 * sim.total.iae);
  EXPECT_NEAR(vr, static_cast<double>(sim.total.vr),
              0.05 * static_cast<double>(sim.total.vr) + 0.5);
  EXPECT_EQ(iae, sim.total.iae) << "the same plant stepped the same way should agree exactly";
}

TEST(StictiondProcess, NotifiesReadyAndFeedsTheWatchdogOnlyWhileScanning) {
  const std::string dir = temp_dir("notify");
  NotifySocket ns(dir + "/notify.sock");
  // WatchdogSec = 0.4 s: pings every 0.2 s while the scan advances.
  Child d({kDaemon, "--config", kShipped, "--socket", dir + "/s.sock"},
          {"NOTIFY_SOCKET=" + dir + "/notify.sock", "WATCHDOG_USEC=400000",
           "STICTIOND_TEST_HOOKS=1", "STICTIOND_TEST_STALL_MS=1500"});
  auto before = ns.collect(2.0);
  ASSERT_FALSE(before.empty()) << d.err();
  std::size_t ready = before.size();
  for (std::size_t i = 0; i < before.size(); ++i)
    if (before[i].second.find("READY=1") != std::string::npos) {
      ready = i;
      break;
    }
  ASSERT_LT(ready, before.size()) << "no READY=1";
  std::vector<double> pings;
  for (std::size_t i = 0; i < before.size(); ++i)
    if (before[i].second.find("WATCHDOG=1") != std::string::npos) {
      EXPECT_GT(i, ready) << "WATCHDOG=1 before READY=1";
      pings.push_back(before[i].first);
    }
  ASSERT_GE(pings.size(), 5u);
  for (std::size_t i = 1; i < pings.size(); ++i) {
    EXPECT_GT(pings[i] - pings[i - 1], 0.1);
    EXPECT_LT(pings[i] - pings[i - 1], 0.35);
  }
  // Stall the scan thread for 1.5 s: at most the check already under way
  // pings, then none until the scan moves again.
  const double t_stall = NotifySocket::now();
  d.signal(SIGUSR1);
  const auto during = ns.collect(1.3);
  int stalled_pings = 0;
  for (const auto& [t, m] : during)
    if (m.find("WATCHDOG=1") != std::string::npos && t - t_stall > 0.3) ++stalled_pings;
  EXPECT_EQ(stalled_pings, 0);
  const auto after = ns.collect(1.5);
  int resumed = 0;
  for (const auto& [t, m] : after) resumed += m.find("WATCHDOG=1") != std::string::npos;
  EXPECT_GE(resumed, 2) << "pings did not resume after the stall";
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(10), 0) << d.err();
  bool stopping = false;
  for (const auto& [t, m] : ns.collect(0.2)) stopping |= m.find("STOPPING=1") != std::string::npos;
  EXPECT_TRUE(stopping);
}

TEST(StictiondProcess, SigtermWritesTheShutdownOpAndExitsZero) {
  const std::string dir = temp_dir("term");
  write_file(dir + "/d.ini",
             "[daemon]\nperiod = 0.01\n[loop.a]\nmode = pi\nshutdown = value\nshutdown_op = 12.5\n"
             "[loop.a.plant]\nstep = 0.001\n");
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", dir + "/s.sock", "--status-json",
           dir + "/status.json"});
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(10), 0) << d.err();
  const auto status = nlohmann::json::parse(read_file(dir + "/status.json"));
  const auto& loop = status.at("loops").at(0);
  EXPECT_EQ(loop.at("op").get<double>(), 12.5);
  // One write per scan, plus the shutdown OP.
  EXPECT_EQ(loop.at("counters").at("writes").get<long>(), loop.at("scan").get<long>() + 1);
  EXPECT_NE(d.err().find("SIGTERM"), std::string::npos);
}

TEST(StictiondProcess, StictionctlDrivesTheRunningDaemon) {
  const std::string dir = temp_dir("ctl");
  const std::string sock = dir + "/s.sock";
  write_file(dir + "/d.ini",
             "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.b]\nmode = manual\n");
  Child d({kDaemon, "--config", dir + "/d.ini", "--socket", sock});
  for (int i = 0; i < 100 && ::access(sock.c_str(), F_OK) != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto st = run({kCtl, "--socket", sock, "status", "--json"}, 10);
  ASSERT_EQ(st.status, 0) << st.err;
  auto j = nlohmann::json::parse(st.out);
  ASSERT_EQ(j.at("loops").size(), 2u);
  EXPECT_EQ(j.at("loops").at(0).at("mode"), "pi");

  EXPECT_EQ(run({kCtl, "--socket", sock, "sp", "a", "55"}, 10).status, 0);
  EXPECT_EQ(run({kCtl, "--socket", sock, "mode", "a", "proposed+knocker"}, 10).status, 0);
  const auto bad_loop = run({kCtl, "--socket", sock, "sp", "zz", "55"}, 10);
  EXPECT_EQ(bad_loop.status, 1);
  EXPECT_NE(bad_loop.err.find("unknown loop \"zz\" (loops: a, b)"), std::string::npos)
      << bad_loop.err;
  const auto bad_mode = run({kCtl, "--socket", sock, "mode", "a", "turbo"}, 10);
  EXPECT_NE(bad_mode.status, 0);
  const auto bad_sp = run({kCtl, "--socket", sock, "sp", "a", "1e9"}, 10);
  EXPECT_EQ(bad_sp.status, 1);
  j = nlohmann::json::parse(run({kCtl, "--socket", sock, "status", "--json"}, 10).out);
  const auto& a = j.at("loops").at(0);
  EXPECT_EQ(a.at("sp").get<double>(), 55.0);  // the bad requests changed nothing
  EXPECT_EQ(a.at("mode"), "proposed+knocker");
  const auto table = run({kCtl, "--socket", sock, "status"}, 10);
  EXPECT_EQ(table.status, 0);
  EXPECT_NE(table.out.find("proposed+knocker"), std::string::npos) << table.out;
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(10), 0) << d.err();
  const auto gone = run({kCtl, "--socket", sock, "status"}, 10);
  EXPECT_EQ(gone.status, 2);
}

TEST(StictiondProcess, SighupRetunesAndKeepsTheOldTuningIfInvalid) {
  const std::string dir = temp_dir("hup");
  const std::string cfg = dir + "/d.ini";
  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 1.74\n");
  Child d({kDaemon, "--config", cfg, "--socket", dir + "/s.sock"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  write_file(cfg,
             "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 2.5\n"
             "[loop.a.vr]\nhysteresis = 1\n");
  d.signal(SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = -1\n");
  d.signal(SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(10), 0);
  const std::string err = d.err();
  EXPECT_NE(err.find("reload: " + cfg + ": 1 loop(s) retuned"), std::string::npos) << err;
  EXPECT_NE(err.find("[loop.a.vr] hysteresis changed but needs a restart; kept"), std::string::npos)
      << err;
  EXPECT_NE(
      err.find("reload refused, old configuration kept: " + cfg + ":6: [loop.a.pi] kc = \"-1\""),
      std::string::npos)
      << err;
}

// A reload reads the file with the --set overrides again: before, it read the
// file alone, so every reload took back what --set had changed (the live keys)
// and warned that the restart-only ones "changed".
TEST(StictiondProcess, SighupKeepsTheSetOverrides) {
  const std::string dir = temp_dir("hup-set");
  const std::string cfg = dir + "/d.ini";
  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 1.74\n");
  Child d({kDaemon, "--config", cfg, "--socket", dir + "/s.sock", "--set", "loop.a.vr.hysteresis=1",
           "--set", "loop.a.sp=61"});
  const std::string sock = dir + "/s.sock";
  for (int k = 0; k < 200 && ::access(sock.c_str(), F_OK) != 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto reload = run({kCtl, "--socket", sock, "reload"}, 20);
  EXPECT_EQ(reload.status, 0) << reload.out << reload.err;
  const auto j = nlohmann::json::parse(run({kCtl, "--socket", sock, "status", "--json"}, 10).out);
  EXPECT_EQ(j.at("loops").at(0).at("sp").get<double>(), 61.0);
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(10), 0);
  const std::string err = d.err();
  EXPECT_NE(err.find("reload: " + cfg + ": 1 loop(s) retuned"), std::string::npos) << err;
  EXPECT_EQ(err.find("changed but needs a restart"), std::string::npos) << err;
}

// The cross-field checks (config/cross_checks.hpp) apply at reload as at load.
TEST(StictiondProcess, SighupRefusesASetPointOutsideThePvRangeWithFileAndLine) {
  const std::string dir = temp_dir("hup-cross");
  const std::string cfg = dir + "/d.ini";
  write_file(cfg, "[daemon]\nperiod = 0.05\nretain_interval = 0\n[loop.a]\nmode = pi\n");
  Child d({kDaemon, "--config", cfg, "--socket", dir + "/s.sock"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  write_file(cfg, "[daemon]\nperiod = 0.05\nretain_interval = 0\n[loop.a]\nmode = pi\nsp = 120\n");
  d.signal(SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(10), 0);
  const std::string err = d.err();
  EXPECT_NE(err.find("reload refused, old configuration kept: " + cfg +
                     ":6: [loop.a] sp = \"120\": a set point within [pv_min, pv_max] = [-10, "
                     "110]"),
            std::string::npos)
      << err;
}

// `stictionctl reload` (systemd's ExecReload=) answers once the reload is
// done: exit 0 with what was retuned, or 1 with the reason the file was
// refused. Reloads asked for on the socket and by SIGHUP at the same time run
// one after the other on the main thread: in the log each "reloading" line is
// followed by its outcome before the next one starts.
TEST(StictiondProcess, StictionctlReloadIsSynchronousAndSerialisedWithSighup) {
  const std::string dir = temp_dir("ctlreload");
  const std::string cfg = dir + "/d.ini";
  const std::string sock = dir + "/s.sock";
  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 1.74\n");
  Child d({kDaemon, "--config", cfg, "--socket", sock});
  for (int i = 0; i < 100 && ::access(sock.c_str(), F_OK) != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));

  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 2.5\n");
  const auto good = run({kCtl, "--socket", sock, "reload"}, 30);
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_EQ(good.out, "reloaded " + cfg + ": 1 loop(s) retuned\n");

  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = -1\n");
  const auto bad = run({kCtl, "--socket", sock, "reload"}, 30);
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.out, "");
  EXPECT_EQ(bad.err.rfind("stictionctl: reload refused, old configuration kept: " + cfg +
                              ":6: [loop.a.pi] kc = \"-1\"",
                          0),
            0u)
      << bad.err;

  write_file(cfg, "[daemon]\nperiod = 0.05\n[loop.a]\nmode = pi\n[loop.a.pi]\nkc = 2.0\n");
  constexpr int kClients = 3;
  std::vector<std::thread> clients;
  std::vector<int> status(kClients, -2);
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      for (int k = 0; k < 3; ++k) {
        const auto r = run({kCtl, "--socket", sock, "reload"}, 30);
        if (r.status != 0) {
          status[static_cast<std::size_t>(c)] = r.status;
          return;
        }
      }
      status[static_cast<std::size_t>(c)] = 0;
    });
  for (int k = 0; k < 5; ++k) {
    d.signal(SIGHUP);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
  }
  for (auto& t : clients) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_EQ(status[static_cast<std::size_t>(c)], 0) << c;
  const auto after = run({kCtl, "--socket", sock, "status"}, 10);
  EXPECT_EQ(after.status, 0) << after.err;
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(10), 0) << d.err();

  // Each "<why>: reloading" is closed by its outcome before the next begins.
  const std::string err = d.err();
  int open = 0, started = 0, by_socket = 0, by_signal = 0;
  std::size_t pos = 0;
  while (pos < err.size()) {
    const std::size_t eol = err.find('\n', pos);
    const std::string line = err.substr(pos, eol == std::string::npos ? eol : eol - pos);
    pos = eol == std::string::npos ? err.size() : eol + 1;
    // More than 10 reloads in 10 s: the log's rate limit (10 per key and
    // window) suppresses the later lines of each key and ends with a summary
    // that quotes the last of them, which is neither a start nor an end. The
    // "reloading" key always leads the outcome keys, so every start that is
    // shown still has its predecessor's outcome shown.
    if (line.find("suppressed ") != std::string::npos) continue;
    if (line.find(": reloading " + cfg) != std::string::npos) {
      EXPECT_EQ(open, 0) << "a reload began before the previous one ended:\n" << err;
      ++open;
      ++started;
      by_socket += line.find("control socket: reloading") != std::string::npos;
      by_signal += line.find("SIGHUP: reloading") != std::string::npos;
    } else if (line.find("loop(s) retuned") != std::string::npos ||
               line.find("reload refused") != std::string::npos) {
      // A refused file logs one line per error: close only once.
      if (open > 0) --open;
    }
  }
  EXPECT_EQ(open, 0);
  EXPECT_GE(by_signal, 1) << err;
  EXPECT_GE(by_socket, 3) << err;  // at least the two above and one of the concurrent ones
  EXPECT_EQ(started, by_socket + by_signal);
}

// A storm of SIGHUPs (100 per second for 3 s, the file changing under them)
// while the scan thread runs every 10 ms: every reload is applied through the
// scan thread's queue, the scan keeps its period, nothing races (the
// ThreadSanitizer stage runs this test too: a reload writing what the scan
// thread reads would be reported there) and SIGTERM still ends it cleanly.
TEST(StictiondProcess, SighupStormKeepsScanningAndRetunesThroughTheQueue) {
  const std::string dir = temp_dir("storm");
  const std::string cfg = dir + "/d.ini";
  const auto config = [&](double kc) {
    write_file(cfg,
               "[daemon]\nperiod = 0.01\n[loop.a]\nmode = proposed+knocker\n"
               "[loop.a.knocker]\nhk = 0.5\ntau = 0.2\n[loop.a.pi]\nkc = " +
                   std::to_string(kc) + "\n[loop.a.plant]\nstep = 0.001\n");
  };
  config(1.74);
  Child d({kDaemon, "--config", cfg, "--socket", dir + "/s.sock", "--status-json",
           dir + "/status.json"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) config(i % 20 == 0 ? 2.0 : 1.74);
    d.signal(SIGHUP);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(20), 0) << d.err();
  const std::string err = d.err();
  std::size_t reloads = 0;
  for (std::size_t p = 0; (p = err.find("1 loop(s) retuned", p)) != std::string::npos; ++p)
    ++reloads;
  RecordProperty("reloads", std::to_string(reloads));
  EXPECT_GE(reloads, 10u) << err.substr(0, 2000);  // signals coalesce; many still got through
  const auto status = nlohmann::json::parse(read_file(dir + "/status.json"));
  const auto& daemon = status.at("daemon");
  EXPECT_EQ(daemon.at("period_s").get<double>(), 0.01);
  // The scan ran all along: about 3.8 s of 10 ms scans (generous for a loaded machine).
  EXPECT_GT(status.at("loops").at(0).at("scan").get<long>(), 150);
}

}  // namespace
}  // namespace stiction
