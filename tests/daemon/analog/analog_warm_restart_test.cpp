// Warm restart against a plant that keeps running: stictiond on the analog
// backend drives stiction-iio-plant (a separate process, as a real valve and
// process are), is SIGKILLed mid-run and started again while the plant runs
// on with the last OP the DAC holds. The first OP after the restart is the
// retained OP plus one velocity-form PI step (exactly, from the retained and
// the new error), and that step is small; a cold start of the same loop
// against the same plant begins far from it.
//
// Times as in config/analog/closed-loop-test.ini (plant 5 x the wall clock,
// 20 ms scans = the paper's 0.1 s).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/numeric.hpp"
#include "config/daemon_config.hpp"
#include "daemon/retained_state.hpp"
#include "support/analog_support.hpp"

namespace stiction {
namespace {

const std::string kDaemon = STICTIOND_BIN;
const std::string kPlant = STICTION_IIO_PLANT_BIN;

struct FirstScan {
  bool ok = false;  // exactly one scan ran
  nlohmann::json loop;
  std::string log;
};

// stictiond for one scan: --duration of two periods runs deadline 1 and stops
// at deadline 2. A first wake-up a whole period late (a loaded machine) skips
// deadline 1 and no scan runs: tried again (a run without a scan saves the
// state it restored, unchanged but for its time).
FirstScan first_scan(const std::string& config, const std::string& state,
                     const std::string& status) {
  FirstScan f;
  for (int attempt = 0; attempt < 5 && !f.ok; ++attempt) {
    const auto r =
        test::run({kDaemon, "--config", config, "--set", "daemon.state_dir=" + state, "--set",
                   "daemon.retain_interval=0.1", "--duration", "0.04", "--status-json", status},
                  60);
    EXPECT_EQ(r.status, 0) << r.err;
    if (r.status != 0) return f;
    f.log = r.err;
    f.loop = nlohmann::json::parse(test::read_file(status)).at("loops").at(0);
    f.ok = f.loop.at("scan").get<long>() == 1;
  }
  return f;
}

daemon::RetainedLoopState read_state(const std::string& path) {
  std::string why;
  const auto s = daemon::decode(test::read_file(path), why);
  EXPECT_TRUE(s) << path << ": " << why;
  return s.value_or(daemon::RetainedLoopState{});
}

TEST(AnalogWarmRestart, SigkillThenTheFirstOpIsTheRetainedOnePlusOnePiStep) {
  const std::string dir = test::temp_dir("analog-warm");
  const std::string config = test::closed_loop_config(dir);
  const std::string state = dir + "/state";
  std::filesystem::create_directories(state);
  const std::string path = state + "/fv101.state";
  test::Child plant({kPlant, "--root", dir + "/iio", "--create", "--speed", "5", "--period", "0.01",
                     "--seed", "1", "--duration", "1000", "--ready", dir + "/ready"});
  for (int k = 0; k < 1000 && ::access((dir + "/ready").c_str(), F_OK) != 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::access((dir + "/ready").c_str(), F_OK), 0) << plant.err();

  // 5 s wall = 25 s of plant time: settled near the set point (HOLD or
  // compensating), the state saved every 0.1 s.
  test::Child daemon({kDaemon, "--config", config, "--set", "daemon.state_dir=" + state, "--set",
                      "daemon.retain_interval=0.1"});
  std::this_thread::sleep_for(std::chrono::seconds(5));
  ASSERT_TRUE(daemon.running()) << daemon.err();
  daemon.signal(SIGKILL);
  EXPECT_EQ(daemon.wait(10), 128 + SIGKILL);
  const daemon::RetainedLoopState kept = read_state(path);
  EXPECT_GT(kept.scan, 50);
  EXPECT_EQ(kept.core.mode, control::Mode::kProposedKnocker);
  // Dead for a moment; the plant runs on at the OP its DAC holds.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  const FirstScan warm = first_scan(config, state, dir + "/warm.json");
  ASSERT_TRUE(warm.ok) << "no run of exactly one scan in 5 tries\n" << warm.log;
  EXPECT_NE(warm.log.find("loop fv101: warm from " + path + " age "), std::string::npos)
      << warm.log;
  const config::DaemonConfig c = config::load_daemon_config(config);
  const control::PiParams& pi = c.loops[0].params.pi;
  const double ts = c.daemon.period;
  const double op = warm.loop.at("op").get<double>();
  const double e = warm.loop.at("e").get<double>();
  const double pi_step = pi.kc * (e - kept.core.e) + pi.kc * ts / pi.ti * e;
  const double jump = op - kept.core.op;
  std::printf(
      "analog warm restart: retained OP %.6f %% (scan %lld, e %.4f %%), first OP after the "
      "restart %.6f %% (e %.4f %%): jump %+.6f %%, one PI step %+.6f %%\n",
      kept.core.op, static_cast<long long>(kept.scan), kept.core.e, op, e, jump, pi_step);
  RecordProperty("retained_op", std::to_string(kept.core.op));
  RecordProperty("first_op", std::to_string(op));
  RecordProperty("jump", std::to_string(jump));
  EXPECT_NEAR(op, clamp(kept.core.op + pi_step, pi.out_min, pi.out_max), 1e-9);
  EXPECT_LE(std::fabs(jump), std::fabs(pi_step) + 1e-9);
  EXPECT_EQ(warm.loop.at("mode"), "proposed+knocker");
  EXPECT_EQ(warm.loop.at("pulse").get<double>(), 0.0) << "no pulse in the first scan";

  // The same plant, the loop started cold: its first OP is far from the valve's.
  std::filesystem::remove(path);
  const FirstScan cold = first_scan(config, state, dir + "/cold.json");
  ASSERT_TRUE(cold.ok) << cold.log;
  EXPECT_NE(cold.log.find("loop fv101: cold: no retained state"), std::string::npos) << cold.log;
  const double cold_jump = cold.loop.at("op").get<double>() - kept.core.op;
  std::printf("analog cold start: first OP %.6f %%: %+.6f %% from the retained OP\n",
              cold.loop.at("op").get<double>(), cold_jump);
  EXPECT_GT(std::fabs(cold_jump), 10.0);
  // The warm start's one PI step is small beside the cold start's jump. Not a
  // fixed bound: the plant runs on at 5 times real time while the daemon is
  // dead, and under qemu-user the restart takes long enough for the error to
  // move 2.4 % (a step of 4.5 % was seen there; 0.1-1 % on amd64).
  EXPECT_LT(std::fabs(jump), 0.5 * std::fabs(cold_jump)) << "a warm start no better than cold";

  plant.signal(SIGTERM);
  EXPECT_EQ(plant.wait(20), 0) << plant.err();
}

}  // namespace
}  // namespace stiction
