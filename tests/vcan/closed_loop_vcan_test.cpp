// Closed loop on vcan: the daemon's scan engine and loop runtime (stictiond's
// code, in-process so its clock can run N times faster) with the socketcan
// backend, against stiction-plant (a separate process, lock-step on the OP
// frames). PI alone to 150 s (indexes over 50-150 s), then proposed+knocker
// by a mode command frame, to 300 s. Compared with 10 stiction-sim runs of the
// same scenario (seeds 1..10). Skipped without vcan.
//
// STICTION_CAN_SPEED (default 10): plant time / wall time.
#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>

#include "can_plant.hpp"
#include "daemon/backends/socketcan_backend_config.hpp"
#include "daemon/daemon_config.hpp"
#include "daemon/loop_runtime.hpp"
#include "daemon/scan_engine.hpp"
#include "runner/scenario.hpp"
#include "vcan_support.hpp"

extern char** environ;

namespace stiction::daemon {
namespace {

constexpr double kSwitch = 150, kEnd = 300, kPiFrom = 50;

struct Plant {
  pid_t pid = -1;
  explicit Plant(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  }
  int stop() {
    if (pid <= 0) return -1;
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~Plant() { stop(); }
};

double speed_from_env() {
  const char* e = std::getenv("STICTION_CAN_SPEED");
  const double v = e != nullptr ? std::atof(e) : 10.0;
  return v > 0 ? v : 10.0;
}

TEST(ClosedLoopVcan, PiThenProposedKnockerAgreesWithStictionSim) {
  STICTION_REQUIRE_VCAN();
  const std::string cfg = STICTION_SOURCE_DIR "/config/can/closed-loop.ini";
  const std::string plant_cfg = STICTION_SOURCE_DIR "/config/can/closed-loop-plant.ini";
  const double speed = speed_from_env();
  DaemonConfig config = load_daemon_config(cfg);
  LoopConfig& loop = config.loops.at(0);
  const double ts = config.daemon.period;
  hal::SocketcanParams p = dynamic_cast<const SocketcanBackendConfig&>(*loop.backend).params();
  p.interface = test::vcan_iface();
  auto backend = std::make_unique<hal::SocketcanBackend>(p);
  const hal::SocketcanBackend& can = *backend;
  std::vector<std::unique_ptr<LoopRuntime>> loops;
  loops.push_back(std::make_unique<LoopRuntime>(loop, std::move(backend)));
  std::string error;
  ASSERT_TRUE(loops[0]->open(error)) << error;
  hal::can::CanSocket host;  // the supervisory host sending the mode command
  ASSERT_TRUE(test::open_peer(host, {}));

  Plant plant({STICTION_PLANT, "--config", cfg, "--plant", plant_cfg, "--interface", p.interface,
               "--sync", "op", "--speed", std::to_string(speed), "--seed", "1"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let it bind and send PV(0)

  rt::LogQueue log;
  EngineOptions eo;
  eo.period_ns = std::llround(ts / speed * 1e9);
  eo.max_scans = std::llround(kEnd / ts);
  ScanEngine engine(eo, loops, log);
  (void)engine.start();

  control::IndexSnapshot pi{};
  bool reset_sent = false, switched = false, hold_seen = false;
  std::int64_t hold_scan = -1;
  while (!engine.finished()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    rt::LogRecord r;
    while (log.try_pop(r)) {
    }
    const auto s = loops[0]->status().read();
    if (!s) continue;
    const double t = static_cast<double>(s->scan) * ts;
    if (!reset_sent && t >= kPiFrom) {
      Command c;
      c.kind = Command::Kind::kResetIndexes;
      c.seq = 1;
      ASSERT_TRUE(engine.socket_commands().try_push(c));
      reset_sent = true;
    }
    if (!switched && t >= kSwitch) {
      pi = s->segment;  // 50 .. 150 s, in pi
      // SP 50.00 %, mode 4 = proposed+knocker
      ASSERT_TRUE(test::send_frame(host, test::frame(0x301, {0x88, 0x13, 0x04})));
      switched = true;
    }
    if (s->state == control::LoopState::kHold && !hold_seen) {
      hold_seen = true;
      hold_scan = s->scan;
    }
  }
  engine.join();
  const LoopStatus end = loops[0]->status().read().value();
  const EngineStatus es = engine.status().read().value();
  EXPECT_EQ(plant.stop(), 0);

  // stiction-sim: the same loop and plant, 10 seeds.
  runner::Scenario sc;
  sc.label = "can-closed-loop";
  sc.ts = ts;
  sc.duration = kEnd;
  sc.modes = {{0, control::Mode::kPi, false}, {kSwitch, control::Mode::kProposedKnocker, false}};
  sc.sp = {{0, 50}};
  sc.load = {{0, 0}};
  sc.windows = {{"pi", kPiFrom, kSwitch}, {"proposed", kSwitch, kEnd}};
  sc.loop = loop.params;
  double pi_sum = 0, pi_seed1 = 0;
  double iae_lo = 1e9, iae_hi = -1, vr_lo = 1e9, vr_hi = -1, pi_lo = 1e9, pi_hi = -1;
  int sim_holds = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    sc.plant = canplant::load_plant_file(plant_cfg, ts, &seed);
    const runner::RunResult rr = runner::run_scenario(sc);
    const auto& w0 = rr.windows.at(0).indexes;
    const auto& w1 = rr.windows.at(1).indexes;
    pi_sum += w0.iae;
    if (seed == 1) pi_seed1 = w0.iae;
    pi_lo = std::min(pi_lo, w0.iae);
    pi_hi = std::max(pi_hi, w0.iae);
    iae_lo = std::min(iae_lo, w1.iae);
    iae_hi = std::max(iae_hi, w1.iae);
    vr_lo = std::min(vr_lo, static_cast<double>(w1.vr));
    vr_hi = std::max(vr_hi, static_cast<double>(w1.vr));
    sim_holds += rr.hold_entries > 0;
  }
  const double pi_mean = pi_sum / 10;
  std::printf("closed loop on vcan at speed %g: %lld scans, %lld overruns, %lld missed\n", speed,
              static_cast<long long>(es.scans), static_cast<long long>(es.overruns),
              static_cast<long long>(es.missed));
  std::printf(
      "  PI 50-150 s: IAE %.4f (stiction-sim: seed 1 %.4f, 10 seeds %.4f..%.4f, mean "
      "%.4f; %+.1f %% of the mean), VR %lld\n",
      pi.iae, pi_seed1, pi_lo, pi_hi, pi_mean, 100 * (pi.iae - pi_mean) / pi_mean,
      static_cast<long long>(pi.vr));
  std::printf(
      "  proposed+knocker 150-300 s: IAE %.4f (stiction-sim %.4f..%.4f), VR %lld "
      "(%g..%g), HOLD %s at %.1f s (stiction-sim: %d of 10 runs), hold %.1f s\n",
      end.segment.iae, iae_lo, iae_hi, static_cast<long long>(end.segment.vr), vr_lo, vr_hi,
      hold_seen ? "reached" : "NOT reached", static_cast<double>(hold_scan) * ts, sim_holds,
      end.segment.hold_time);
  std::printf(
      "  PV frame received -> OP frame sent (daemon, ns): p50 %lld, p99 %lld, max %lld; "
      "scan execution p50 %lld p99 %lld ns\n",
      static_cast<long long>(end.pv_to_op.p50), static_cast<long long>(end.pv_to_op.p99),
      static_cast<long long>(end.pv_to_op.max), static_cast<long long>(es.execution.p50),
      static_cast<long long>(es.execution.p99));
  std::printf(
      "  backend: %llu PV frames, %llu malformed, %llu timeouts, %llu kernel drops; "
      "%llu faults\n",
      static_cast<unsigned long long>(can.stats().pv_frames),
      static_cast<unsigned long long>(can.stats().rx_malformed),
      static_cast<unsigned long long>(can.stats().pv_timeouts),
      static_cast<unsigned long long>(can.stats().kernel_drops),
      static_cast<unsigned long long>(end.faults));

  // max_scans counts deadlines; a missed one (an overrun re-phases) has no scan
  EXPECT_NEAR(static_cast<double>(end.scan + es.missed), kEnd / ts, 1.0);
  EXPECT_EQ(end.mode, control::Mode::kProposedKnocker);
  EXPECT_NEAR(pi.duration, kSwitch - kPiFrom, 1.0);
  EXPECT_LE(std::abs(pi.iae - pi_mean), 0.10 * pi_mean) << "PI-only IAE vs stiction-sim's mean";
  EXPECT_TRUE(hold_seen) << "the loop never reached HOLD";
  EXPECT_GE(end.segment.iae, iae_lo);
  EXPECT_LE(end.segment.iae, iae_hi);
  EXPECT_GE(static_cast<double>(end.segment.vr), vr_lo);
  EXPECT_LE(static_cast<double>(end.segment.vr), vr_hi);
  EXPECT_LE(end.faults, 1u);  // at most the start, before the first PV frame
}

}  // namespace
}  // namespace stiction::daemon
