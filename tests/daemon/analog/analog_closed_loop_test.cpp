// stictiond on the analog backend against stiction-iio-plant, two processes
// talking through the files of a fake IIO tree in a temporary folder: the loop
// reaches HOLD; a wire break (2.0 mA) puts it in FAILSAFE one confirmation time
// (within one scan) later; when the current returns it recovers bumplessly.
//
// The test starts the wire break itself (SIGUSR1 to the plant) once it sees
// HOLD, and stops the daemon (SIGTERM) once control is back: on a slow or
// emulated machine the daemon starts later and HOLD comes later in plant
// time, so a break at a fixed plant time could miss HOLD altogether.
//
// The plant runs 5 x faster than the wall clock and the configuration's times
// are scaled to match (config/analog/closed-loop-test.ini): a 20 ms scan is the
// paper's 0.1 s. Logic is checked exactly (scan counts, counters, the held OP);
// wall-clock figures, which measure this shared machine, with tolerances.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "common/numeric.hpp"
#include "ctl/control_client.hpp"
#include "support/analog_support.hpp"

namespace stiction {
namespace {

const std::string kDaemon = STICTIOND_BIN;
const std::string kPlant = STICTION_IIO_PLANT_BIN;

constexpr double kPeriod = 0.02;   // [daemon] period, s
constexpr double kConfirm = 0.1;   // [analog_in] confirm, s
constexpr double kRecovery = 0.2;  // [failsafe] recovery, s
constexpr double kKc = 1.74, kTi = 0.228;

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Obs {
  std::int64_t mono;  // when the answer came
  std::int64_t scan;
  std::string state;
  double op, e, uc, pulse, failsafe_time;
  std::uint64_t confirming, ne43_faults, read_errors, faults;
};

Obs parse(const nlohmann::json& status, std::int64_t now) {
  const auto& l = status.at("loops").at(0);
  const auto& c = l.at("counters");
  const auto num = [](const nlohmann::json& j) {
    return j.is_number() ? j.get<double>() : std::nan("");
  };
  return Obs{now,
             l.at("scan").get<std::int64_t>(),
             l.at("state").get<std::string>(),
             num(l.at("op")),
             num(l.at("e")),
             num(l.at("uc")),
             num(l.at("pulse")),
             l.at("failsafe_time_s").get<double>(),
             c.value("confirming_scans", std::uint64_t{0}),
             c.value("ne43_faults", std::uint64_t{0}),
             c.value("read_errors", std::uint64_t{0}),
             l.at("faults").at("count").get<std::uint64_t>()};
}

/// The first "event KIND t=20.01 mono_ns=123 pv_ma=2" line's FIELD= value as
/// text ("" if absent).
std::string event_field(const std::string& out, const std::string& kind, const std::string& field) {
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("event " + kind + " ", 0) != 0) continue;
    const auto p = line.find(" " + field + "=");
    if (p == std::string::npos) return "";
    const auto from = p + field.size() + 2;
    return line.substr(from, line.find(' ', from) - from);
  }
  return "";
}

std::int64_t event_mono(const std::string& out, const std::string& kind) {
  const std::string v = event_field(out, kind, "mono_ns");
  return v.empty() ? 0 : std::stoll(v);
}

double event_plant_time(const std::string& out, const std::string& kind) {
  const std::string v = event_field(out, kind, "t");
  return v.empty() ? kNaN : std::stod(v);
}

TEST(AnalogClosedLoop, HoldWireBreakFailsafeAndBumplessRecovery) {
  const std::string dir = test::temp_dir("analog-cl");
  const std::string config = test::closed_loop_config(dir);
  const std::string socket = dir + "/control.sock";
  // A 4 s (plant time) wire break on SIGUSR1; HOLD comes at 8-19 s of plant
  // time after the daemon starts in these runs (9.6 s in-process).
  test::Child plant({kPlant, "--root", dir + "/iio", "--create", "--speed", "5", "--period", "0.01",
                     "--seed", "1", "--duration", "400", "--fault-on-signal", "4", "--trace",
                     dir + "/trace.csv", "--ready", dir + "/ready"});
  for (int k = 0; k < 1000 && ::access((dir + "/ready").c_str(), F_OK) != 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::access((dir + "/ready").c_str(), F_OK), 0) << plant.err();
  const std::int64_t plant_start = std::stoll(test::read_file(dir + "/ready"));

  // --duration only bounds a run that goes wrong; the test ends it.
  test::Child daemon(
      {kDaemon, "--config", config, "--duration", "70", "--status-json", dir + "/status.json"});
  std::vector<Obs> obs;
  constexpr double kHoldTimeout = 40.0;   // s wall = 200 s plant: far past the HOLD seen
  constexpr double kAfterRecovery = 1.0;  // s wall polled after control is back
  std::int64_t triggered = 0, recovered = 0;
  {
    std::unique_ptr<ctl::ControlClient> client;
    for (int k = 0; k < 500 && !client && daemon.running(); ++k) {
      try {
        client = std::make_unique<ctl::ControlClient>(socket, std::chrono::milliseconds(500));
      } catch (const ctl::ControlClientError&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    ASSERT_TRUE(client) << daemon.err();
    const std::int64_t polling_since = mono_ns();
    bool seen_failsafe = false;
    while (daemon.running()) {
      try {
        const nlohmann::json s = client->request({{"cmd", "status"}});
        obs.push_back(parse(s, mono_ns()));
      } catch (const ctl::ControlClientError&) {
        break;  // the daemon is stopping
      }
      const Obs& o = obs.back();
      if (triggered == 0 && o.state == "HOLD") {
        plant.signal(SIGUSR1);
        triggered = mono_ns();
      }
      seen_failsafe = seen_failsafe || o.state == "FAILSAFE";
      if (recovered == 0 && seen_failsafe && o.state != "FAILSAFE") recovered = o.mono;
      const bool done =
          recovered != 0 && static_cast<double>(o.mono - recovered) * 1e-9 > kAfterRecovery;
      const bool no_hold =
          triggered == 0 && static_cast<double>(o.mono - polling_since) * 1e-9 > kHoldTimeout;
      if (done || no_hold) {
        daemon.signal(SIGTERM);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  }
  ASSERT_GT(triggered, 0) << "no HOLD in " << kHoldTimeout << " s (wall) of polling";
  ASSERT_EQ(daemon.wait(20), 0) << daemon.err();
  plant.signal(SIGTERM);
  ASSERT_EQ(plant.wait(20), 0) << plant.err();
  ASSERT_GT(obs.size(), 200u);

  const std::int64_t brk = event_mono(plant.out(), "fault");
  const std::int64_t restore = event_mono(plant.out(), "restore");
  ASSERT_GT(brk, 0) << plant.out();
  ASSERT_GT(restore, brk) << plant.out();
  // --fault-on-signal 4: 4 s of plant time, 400 exchanges of 0.01 s.
  EXPECT_NEAR(event_plant_time(plant.out(), "restore") - event_plant_time(plant.out(), "fault"),
              4.0, 1e-6)
      << plant.out();
  const auto P = static_cast<std::int64_t>(kPeriod * 1e9);
  // The daemon's scan phase: scan c (1-based count) ran at about phase + c P.
  std::int64_t phase = obs.front().mono - obs.front().scan * P;
  for (const Obs& o : obs) phase = std::min(phase, o.mono - o.scan * P);

  // 1. HOLD before the wire break.
  const Obs* hold = nullptr;
  for (const Obs& o : obs)
    if (o.state == "HOLD" && o.mono < brk) {
      hold = &o;
      break;
    }
  ASSERT_NE(hold, nullptr) << "no HOLD before the wire break";
  ASSERT_GT(brk, triggered) << "the break came before the test asked for it";
  const double hold_wall = static_cast<double>(hold->mono - plant_start) * 1e-9;

  // 2. FAILSAFE after the confirmation time.
  std::size_t f = 0;
  while (f < obs.size() && obs[f].state != "FAILSAFE") ++f;
  ASSERT_LT(f, obs.size()) << "never FAILSAFE";
  const Obs& first_fs = obs[f];
  ASSERT_GT(first_fs.mono, brk);
  const std::int64_t entry_scan =
      first_fs.scan - std::llround(first_fs.failsafe_time / kPeriod) + 1;
  const double delay_scan = static_cast<double>(phase + entry_scan * P - brk) * 1e-9;
  const double delay_seen = static_cast<double>(first_fs.mono - brk) * 1e-9;
  EXPECT_EQ(first_fs.confirming, 5u) << "0.1 s of confirmation = 5 scans, exactly";
  EXPECT_EQ(first_fs.ne43_faults, 1u);
  // The first 2.0 mA read is the first scan after the break (<= 1 scan), the
  // fault exactly 5 scans later: [confirm, confirm + 1 scan], +-10 ms of the
  // machine's wake-up latency.
  EXPECT_GE(delay_scan, kConfirm - 0.010);
  EXPECT_LE(delay_scan, kConfirm + kPeriod + 0.010);
  EXPECT_LE(delay_seen, kConfirm + kPeriod + 0.150);  // + polling and scheduling
  // The OP held from the break to recovery (confirmation: hold; FAILSAFE: hold
  // last). The last status before the break is HOLD, whose OP stands still, so
  // it is the last good scan's OP even when the poller (slow on an emulated
  // machine) missed the scans just before the break.
  std::size_t before = f;
  while (before > 0 && obs[before - 1].mono >= brk) --before;
  ASSERT_GT(before, 0u);
  const Obs& last_before = obs[before - 1];
  ASSERT_EQ(last_before.state, "HOLD")
      << "the loop left HOLD before the break (scan " << last_before.scan << ")";
  const double op_held = last_before.op;
  ASSERT_TRUE(std::isfinite(op_held));

  // 3. Recovery: FAILSAFE until 0.2 s of valid PV, then control resumes.
  std::size_t last_fs = f;
  while (last_fs + 1 < obs.size() && obs[last_fs + 1].state == "FAILSAFE") ++last_fs;
  ASSERT_LT(last_fs + 1, obs.size()) << "never left FAILSAFE";
  for (std::size_t i = f; i <= last_fs; ++i) {
    EXPECT_EQ(obs[i].op, op_held) << "FAILSAFE holds the last OP (scan " << obs[i].scan << ")";
  }
  for (const Obs& o : obs) {
    if (o.mono > brk && o.scan < entry_scan) {
      EXPECT_EQ(o.op, op_held) << "confirming: the OP is held (scan " << o.scan << ")";
    }
  }
  const Obs& fs_end = obs[last_fs];
  const Obs& back = obs[last_fs + 1];
  const double recovered_after = static_cast<double>(back.mono - restore) * 1e-9;
  EXPECT_GE(recovered_after, kRecovery - kPeriod - 0.010);
  EXPECT_LE(recovered_after, kRecovery + kPeriod + 0.150);
  const double jump = back.op - op_held;
  const std::int64_t gap = back.scan - fs_end.scan;
  EXPECT_LE(gap, 3) << "the poller missed the recovery scans (machine too busy)";
  if (gap == 1 && back.state != "HOLD") {
    // Consecutive scans: exactly the velocity-form PI increment, no bump.
    EXPECT_NEAR(back.op, op_held + kKc * (back.e - fs_end.e) + kKc * kPeriod / kTi * back.e, 1e-6);
  } else if (gap == 1) {
    EXPECT_EQ(back.op, op_held);
  }
  EXPECT_EQ(back.pulse, 0.0);       // the Knocker is re-armed, its first pulse later
  EXPECT_LT(std::fabs(jump), 2.0);  // a PI step at small error, whatever the gap

  // 4. One fault in all; the final status agrees.
  const nlohmann::json final_status = nlohmann::json::parse(test::read_file(dir + "/status.json"));
  const auto& loop = final_status.at("loops").at(0);
  EXPECT_EQ(loop.at("faults").at("count"), 1);
  EXPECT_NE(loop.at("state"), "FAILSAFE");
  EXPECT_EQ(loop.at("counters").at("readback_errors"), 0);
  const std::uint64_t torn = loop.at("counters").at("read_errors").get<std::uint64_t>();

  std::cout << "HOLD first seen at " << hold_wall << " s wall (" << hold_wall * 5
            << " s plant) after the plant started\n"
            << "wire break -> FAILSAFE: " << delay_scan * 1e3 << " ms by the scan clock, "
            << delay_seen * 1e3 << " ms as polled (confirm " << kConfirm * 1e3 << " ms, scan "
            << kPeriod * 1e3 << " ms)\n"
            << "current back -> control: " << recovered_after * 1e3 << " ms (recovery "
            << kRecovery * 1e3 << " ms); OP jump at recovery " << jump << " % over " << gap
            << " scan(s), state " << back.state << "\n"
            << "unreadable/torn reads " << torn << "; " << obs.size() << " status polls\n";
  RecordProperty("hold_wall_s", std::to_string(hold_wall));
  RecordProperty("failsafe_delay_ms", std::to_string(delay_scan * 1e3));
  RecordProperty("op_jump_at_recovery", std::to_string(jump));
}

}  // namespace
}  // namespace stiction
