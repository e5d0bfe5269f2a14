#include "control/loop.hpp"
#include "paper_loop_params.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>
#include <numbers>

#include "common/numeric.hpp"
#include "control/knocker.hpp"
#include "control/pi_controller.hpp"

namespace stiction::control {
namespace {

LoopParams paper() {
  return paper_loop_params();
}

TEST(Loop, ValidateNamesBlockAndKey) {
  EXPECT_FALSE(validate(paper()));
  LoopParams p = paper();
  p.knocker.hk = 0.52;
  const ParamError e = validate(p);
  EXPECT_EQ(e.block, "knocker");
  EXPECT_EQ(e.key, "hk");
  p = paper();
  p.ts = 0.1;
  p.supervisor.tp = 2.05;
  EXPECT_EQ(validate(p).key, "tp");
  p = paper();
  p.f_osc = 5.0;  // fc = 10 Hz, above Nyquist at 20 Hz sampling
  EXPECT_EQ(validate(p).key, "f_osc");
}

TEST(Loop, PiModeIsThePiController) {
  Loop loop(paper(), Mode::kPi);
  PiController pi(paper().pi, 0.05);
  pi.reset(0.0);
  for (int k = 0; k < 100; ++k) {
    const double pv = 40.0 + 0.1 * k;
    const auto out = loop.step({50.0, pv});
    ASSERT_DOUBLE_EQ(out.op, pi.step(50.0 - pv));
    ASSERT_EQ(out.state, LoopState::kPi);
    ASSERT_EQ(out.pulse, 0.0);
  }
}

TEST(Loop, PiKnockerAddsEquationThreePulses) {
  Loop loop(paper(), Mode::kPiKnocker);
  Knocker ref(paper().knocker, 0.05);
  int pulses = 0;
  for (int k = 0; k < 200; ++k) {
    const double pv = 45.0 + 3.0 * std::sin(0.05 * k);
    const auto out = loop.step({50.0, pv});
    const double expected = k == 0 ? (ref.reset(out.uc), 0.0) : ref.step(out.uc);
    ASSERT_DOUBLE_EQ(out.pulse, expected) << "scan " << k;
    ASSERT_DOUBLE_EQ(out.op, clamp(out.uc + out.pulse, 0, 100));
    ASSERT_EQ(out.state, LoopState::kCompensating);
    pulses += out.pulse != 0.0;
  }
  EXPECT_EQ(pulses, 19 * 4);  // onsets at scans 10, 20, ..., 190, 4 scans each
}

TEST(Loop, ProposedHoldsTheOutputThenRearms) {
  Loop loop(paper(), Mode::kProposedKnocker);
  // A loop settled 0.3 % off set point: calm error -> HOLD after one window.
  LoopOutput out{};
  int k = 0;
  for (; k < 200 && out.state != LoopState::kHold; ++k) out = loop.step({50.0, 49.7});
  ASSERT_EQ(out.state, LoopState::kHold);
  EXPECT_EQ(k, 40);  // N_P scans: the first scan arms the mode and counts
  EXPECT_NEAR(loop.supervisor().delta2(), 0.3, 1e-12);
  const double held = out.op;
  for (int i = 0; i < 500; ++i) {
    out = loop.step({50.0, 49.75 + 0.1 * std::fabs(std::sin(i))});  // |e| in [0.15, 0.25]
    ASSERT_EQ(out.state, LoopState::kHold);
    ASSERT_EQ(out.op, held);
    ASSERT_EQ(out.pulse, 0.0);
  }
  // Set-point change: |e| = 5 for N_R = 4 scans re-arms; the PI resumes bumplessly.
  for (int i = 0; i < 3; ++i) ASSERT_EQ(loop.step({55.0, 50.0}).state, LoopState::kHold);
  out = loop.step({55.0, 50.0});
  EXPECT_EQ(out.state, LoopState::kCompensating);
  EXPECT_NEAR(out.op, held + 1.74 * 0.05 / 1.14 * 5.0, 1e-9);  // no proportional kick: e unchanged
  EXPECT_EQ(out.pulse, 0.0);  // the generator is armed on this scan
}

TEST(Loop, BandedHoldsOnlyNearSetPointAndFreezesTheSameWay) {
  // No noise: the band is its floor (band_min 0.02 %). A loop calm 0.3 % off
  // set point is never held (the paper's supervisor holds it after 40 scans);
  // one 0.01 % off is held once the noise window (10 s = 200 scans, its 200th
  // residual with the 202nd sample) is full, with the PI frozen and no pulses.
  LoopParams p = paper();
  Loop off(p, Mode::kBandedKnocker), near(p, Mode::kBandedKnocker);
  LoopOutput out{};
  for (int k = 0; k < 2000; ++k)
    ASSERT_EQ(off.step({50.0, 49.7}).state, LoopState::kCompensating) << "scan " << k;
  int k = 0;
  for (; k < 1000 && out.state != LoopState::kHold; ++k) out = near.step({50.0, 49.99});
  ASSERT_EQ(out.state, LoopState::kHold);
  EXPECT_EQ(k, 202);
  EXPECT_DOUBLE_EQ(near.banded_supervisor().entry_band(), 0.02);
  const double held = out.op;
  for (int i = 0; i < 100; ++i) {
    out = near.step({50.0, 49.99});
    ASSERT_EQ(out.op, held);
    ASSERT_EQ(out.pulse, 0.0);
  }
  // A set-point step leaves HOLD after N_R = 4 scans (the fast re-arm).
  for (int i = 0; i < 3; ++i) ASSERT_EQ(near.step({55.0, 50.0}).state, LoopState::kHold);
  EXPECT_EQ(near.step({55.0, 50.0}).state, LoopState::kCompensating);
}

TEST(Loop, BandedEnteredFromPiOnAStillValveAtSetPointHoldsAtOnce) {
  // The banded supervisor watches the PI scans: after 300 of them 0.01 % off
  // set point (noise window and calm window full) the banded mode holds on its
  // first scan, with no pulse. One uncertain scan is a gap: the mode then
  // starts on empty windows and holds a full TP (40 scans) later.
  LoopParams p = paper();
  Loop direct(p, Mode::kPi), gap(p, Mode::kPi);
  for (int k = 0; k < 300; ++k) {
    direct.step({50.0, 49.99});
    gap.step({50.0, 49.99});
  }
  direct.set_mode(Mode::kBandedKnocker);
  const LoopOutput out = direct.step({50.0, 49.99});
  EXPECT_EQ(out.state, LoopState::kHold);
  EXPECT_EQ(out.pulse, 0.0);
  gap.step({50.0, 49.99, PvQuality::kUncertain});
  gap.set_mode(Mode::kBandedKnocker);
  int k = 1;
  for (; k < 100 && gap.step({50.0, 49.99}).state != LoopState::kHold; ++k) {
  }
  EXPECT_EQ(k, 40);
}

TEST(Loop, FailsafeHoldsLastOpAndRecoversBumplessly) {
  Loop loop(paper(), Mode::kPi);
  LoopOutput out{};
  for (int k = 0; k < 50; ++k) out = loop.step({50.0, 48.0});
  const double last = out.op;
  out = loop.step({50.0, kNaN});
  EXPECT_EQ(out.state, LoopState::kFailsafe);
  EXPECT_EQ(out.op, last);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(loop.step({50.0, 0.0, PvQuality::kBad}).op, last);
  // Good PV for recovery = 1 s = 20 scans: scans 1..19 stay in FAILSAFE ...
  for (int k = 1; k < 20; ++k) {
    out = loop.step({50.0, 49.0});
    ASSERT_EQ(out.state, LoopState::kFailsafe) << k;
    ASSERT_EQ(out.op, last);
  }
  // ... the 20th resumes from the held output with one integral increment.
  out = loop.step({50.0, 49.0});
  EXPECT_EQ(out.state, LoopState::kPi);
  EXPECT_NEAR(out.op, last + 1.74 * 0.05 / 1.14 * 1.0, 1e-9);
}

TEST(Loop, FailsafeFixedOp) {
  LoopParams p = paper();
  p.failsafe = FailsafeParams{FailsafeParams::Action::kFixed, 12.5, 0.0};
  Loop loop(p, Mode::kProposedKnocker);
  for (int k = 0; k < 30; ++k) loop.step({50.0, 45.0});
  const auto out = loop.step({50.0, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(out.state, LoopState::kFailsafe);
  EXPECT_EQ(out.op, 12.5);
  EXPECT_EQ(out.pulse, 0.0);
  // recovery = 0: the first good scan resumes (COMPENSATING, generator re-armed).
  const auto back = loop.step({50.0, 45.0});
  EXPECT_EQ(back.state, LoopState::kCompensating);
  EXPECT_NEAR(back.uc, 12.5 + 1.74 * 0.05 / 1.14 * 5.0, 1e-9);
}

TEST(Loop, UncertainPvHoldsOpWithoutIntegrating) {
  Loop loop(paper(), Mode::kPi);
  LoopOutput out{};
  for (int k = 0; k < 20; ++k) out = loop.step({50.0, 45.0});
  const double op = out.op;
  for (int k = 0; k < 50; ++k) {
    out = loop.step({50.0, 45.0, PvQuality::kUncertain});
    ASSERT_EQ(out.op, op);
    ASSERT_EQ(out.state, LoopState::kPi);
  }
  out = loop.step({50.0, 45.0});
  EXPECT_NEAR(out.op, op + 1.74 * 0.05 / 1.14 * 5.0, 1e-9);  // integrated one scan only
}

TEST(Loop, ManualAndBumplessTransfer) {
  Loop loop(paper(), Mode::kPi);
  LoopOutput out{};
  for (int k = 0; k < 20; ++k) out = loop.step({50.0, 47.0});
  loop.set_mode(Mode::kManual);
  EXPECT_EQ(loop.manual_op(), out.op);  // auto -> manual keeps OP
  loop.set_manual_op(33.0);
  for (int k = 0; k < 5; ++k) ASSERT_EQ(loop.step({50.0, 47.0}).op, 33.0);
  EXPECT_EQ(loop.step({50.0, 47.0}).state, LoopState::kManual);
  loop.set_mode(Mode::kPi);
  out = loop.step({50.0, 46.0});  // manual -> auto from 33 %
  EXPECT_NEAR(out.op, 33.0 + 1.74 * (4.0 - 3.0) + 1.74 * 0.05 / 1.14 * 4.0, 1e-9);
}

TEST(Loop, MeasuredOscillationSetsTheErrorFilter) {
  LoopParams p = paper();
  p.f_osc = 0.0;  // measure
  Loop loop(p, Mode::kPi);
  EXPECT_DOUBLE_EQ(loop.measured_f_osc(), 0.0);
  for (int k = 0; k < 1200; ++k)  // 60 s of a 3.4 s error oscillation
    loop.step({50.0, 50.0 - 2.0 * std::sin(2 * std::numbers::pi * k * 0.05 / 3.4)});
  EXPECT_NEAR(loop.measured_f_osc(), 1 / 3.4, 0.003);
  loop.set_mode(Mode::kProposedKnocker);
  loop.step({50.0, 50.0});
  EXPECT_NEAR(loop.filter_cutoff(), 2 / 3.4, 0.006);
  // Configured f_osc wins over the measurement.
  p.f_osc = 0.25;
  ASSERT_TRUE(loop.retune(p));
  loop.set_mode(Mode::kPi);
  loop.step({50.0, 50.0});
  loop.set_mode(Mode::kProposedCr);
  loop.step({50.0, 50.0});
  EXPECT_DOUBLE_EQ(loop.filter_cutoff(), 0.5);
}

TEST(Loop, RetuneRefusesInvalidOrPeriodChange) {
  Loop loop(paper(), Mode::kPi);
  LoopParams p = paper();
  p.ts = 0.1;
  EXPECT_FALSE(loop.retune(p));
  p = paper();
  p.pi.kc = -1;
  EXPECT_FALSE(loop.retune(p));
  EXPECT_EQ(loop.params().pi.kc, 1.74);
}

TEST(Loop, SegmentIndexesRestartOnModeChange) {
  Loop loop(paper(), Mode::kPi);
  for (int k = 0; k < 100; ++k) loop.step({50.0, 48.0});
  loop.set_mode(Mode::kPiCr);
  for (int k = 0; k < 100; ++k) loop.step({50.0, 49.0});
  EXPECT_DOUBLE_EQ(loop.segment_indexes().iae, 1.0);
  EXPECT_DOUBLE_EQ(loop.total_indexes().iae, 1.5);
  EXPECT_DOUBLE_EQ(loop.total_indexes().duration, 10.0);
}

}  // namespace
}  // namespace stiction::control
