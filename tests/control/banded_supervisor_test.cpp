#include "control/banded_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/numeric.hpp"
#include "control/butterworth_lowpass.hpp"

namespace stiction::control {
namespace {

constexpr double kTs = 0.05;
// The paper's window (delta1 0.3 %/s, TP 2 s = 40 scans, N_R 4, fc 0.6 Hz) and
// bands of 1 and 1.5 sigma with a noise window of 8 scans, so the noise
// estimate is ready long before the calm window is full.
const SupervisorParams kCommon{0.3, 2.0, 1.0, 0.0, 4, 0.6};
constexpr int kNp = 40;

BandedParams banded(double noise_window = 8 * kTs) {
  BandedParams b;
  b.band_sigmas = 1.0;
  b.exit_sigmas = 1.5;
  b.band_min = 0.02;
  b.rearm_sigmas = 4.0;
  b.offset_sigmas = 20.0;  // off: the tests of the bands alone
  b.noise.window = noise_window;
  return b;
}

// e = m + c (-1)^k: the noise estimate is exactly 1.4826 * 4c / sqrt(6), and the
// filter's double zero at Nyquist removes the alternation from ef (up to a
// small transient), so ef follows m.
constexpr double kC = 0.1;
const double kSigma = 1.482602218505602 / 2.449489742783178 * 4 * kC;  // 0.2421

double noisy(double m, int k) {
  return m + (k % 2 ? -kC : kC);
}

TEST(BandedSupervisor, ValidatesItsBands) {
  EXPECT_FALSE(banded().validate(kTs));
  BandedParams b = banded();
  b.exit_sigmas = 0.9;  // below the entry band
  EXPECT_STREQ(b.validate(kTs).key, "exit_sigmas");
  b = banded();
  b.band_sigmas = 0.05;
  EXPECT_STREQ(b.validate(kTs).key, "band_sigmas");
  b = banded();
  b.rearm_sigmas = 0.5;
  EXPECT_STREQ(b.validate(kTs).key, "rearm_sigmas");
  b = banded();
  b.offset_sigmas = 0.05;
  EXPECT_STREQ(b.validate(kTs).key, "offset_sigmas");
  b = banded(0.33);  // not a whole number of scans
  EXPECT_STREQ(b.validate(kTs).key, "noise_window");
}

TEST(BandedSupervisor, EntersHoldAfterAFullCalmWindowInsideTheBand) {
  // m = 0.01 %: inside even the floor (0.02 %) the band has on the first two
  // scans, before the noise estimate has a residual.
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.01);
  for (int k = 1; k < kNp; ++k) {
    const auto out = s.step(noisy(0.01, k));
    ASSERT_EQ(out.state, SupervisorState::kCompensating) << "scan " << k;
  }
  const auto out = s.step(noisy(0.01, kNp));
  EXPECT_TRUE(out.entered_hold);
  EXPECT_NEAR(s.sigma(), kSigma, 1e-12);
  EXPECT_NEAR(s.entry_band(), kSigma, 1e-12);
  EXPECT_NEAR(s.exit_band(), 1.5 * kSigma, 1e-12);
}

TEST(BandedSupervisor, NeverHoldsACalmErrorOutsideTheBand) {
  // The paper's supervisor would hold this loop (calm, 0.3 % off) after 40 scans.
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.3);
  for (int k = 1; k <= 2000; ++k)
    ASSERT_EQ(s.step(noisy(0.3, k)).state, SupervisorState::kCompensating) << "scan " << k;
  EXPECT_GT(std::fabs(s.filtered_error()), s.entry_band());
}

TEST(BandedSupervisor, WaitsForTheNoiseEstimate) {
  // Noise window 80 scans: its 80th residual comes with the 82nd sample (the
  // reset value is not one), so HOLD waits past the 40-scan calm window.
  BandedSupervisor s(kCommon, banded(80 * kTs), kTs);
  s.reset(0.0);
  int entered = -1;
  for (int k = 1; k <= 200 && entered < 0; ++k) {
    const auto out = s.step(noisy(0.0, k));
    ASSERT_EQ(s.noise_ready(), k >= 82) << "scan " << k;
    if (out.entered_hold) entered = k;
  }
  EXPECT_EQ(entered, 82);
}

TEST(BandedSupervisor, TheBandMustHoldForTheWholeWindow) {
  // delta1 so large that every scan is calm: the band alone decides. ef starts
  // at 0.5 (outside) and decays once e drops to 0; HOLD comes exactly N_P
  // scans after the first scan with |ef| <= the band.
  SupervisorParams c = kCommon;
  c.delta1 = 1000;
  BandedSupervisor s(c, banded(), kTs);
  ButterworthLowpass ef(ButterworthParams{c.filter_hz}, kTs);
  s.reset(0.5);
  ef.reset(0.5);
  int first_inside = -1, entered = -1;
  for (int k = 1; k <= 400 && entered < 0; ++k) {
    const double e = k < 10 ? 0.5 : noisy(0.0, k);
    const double f = ef.step(e);
    const auto out = s.step(e);
    ASSERT_DOUBLE_EQ(s.filtered_error(), f);
    // The band is the floor until the noise window holds the alternation.
    if (first_inside < 0 && std::fabs(f) <= s.entry_band()) first_inside = k;
    if (first_inside > 0 && std::fabs(f) > s.entry_band()) first_inside = -1;  // must stay in
    if (out.entered_hold) entered = k;
  }
  ASSERT_GT(first_inside, 10);
  EXPECT_EQ(entered, first_inside + kNp - 1);
}

TEST(BandedSupervisor, AHeldErrorBetweenTheBandsStaysHeld) {
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.0);
  int k = 1;
  for (; k <= kNp; ++k) s.step(noisy(0.0, k));
  ASSERT_EQ(s.state(), SupervisorState::kHold);
  // 0.3 %: above the entry band (0.242), below the exit band (0.363).
  for (int i = 0; i < 2000; ++i, ++k)
    ASSERT_EQ(s.step(noisy(0.3, k)).state, SupervisorState::kHold) << "scan " << k;
}

TEST(BandedSupervisor, LeavesHoldNrScansAfterTheFilteredErrorLeavesTheExitBand) {
  BandedSupervisor s(kCommon, banded(), kTs);
  ButterworthLowpass ef(ButterworthParams{kCommon.filter_hz}, kTs);
  s.reset(0.0);
  ef.reset(0.0);
  int k = 1;
  for (; k <= kNp; ++k) {
    s.step(noisy(0.0, k));
    ef.step(noisy(0.0, k));
  }
  ASSERT_EQ(s.state(), SupervisorState::kHold);
  // A held error of 0.6 % (below the fast threshold 0.242 + 4 * 0.242 = 1.21 %):
  // the exit is the filtered one.
  int first_out = -1, left = -1;
  for (; k <= 1000 && left < 0; ++k) {
    const double f = ef.step(noisy(0.6, k));
    const auto out = s.step(noisy(0.6, k));
    if (first_out < 0 && std::fabs(f) > 1.5 * kSigma) first_out = k;
    if (out.left_hold) left = k;
  }
  ASSERT_GT(first_out, 0);
  EXPECT_EQ(left, first_out + 4 - 1);
  EXPECT_NEAR(s.sigma(), kSigma, 1e-12);  // the step's two residuals do not move the median
}

TEST(BandedSupervisor, ASetPointStepRearmsAfterExactlyNrScans) {
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.0);
  int k = 1;
  for (; k <= kNp; ++k) s.step(noisy(0.0, k));
  ASSERT_EQ(s.state(), SupervisorState::kHold);
  for (int i = 0; i < 3; ++i, ++k) {
    ASSERT_EQ(s.step(noisy(5.0, k)).state, SupervisorState::kHold);
    // On the step's first scan ef is still inside the exit band, so the
    // filtered exit (N_R scans beyond it) could not fire by the 4th.
    if (i == 0) {
      ASSERT_LT(std::fabs(s.filtered_error()), 1.5 * kSigma);
    }
  }
  EXPECT_TRUE(s.step(noisy(5.0, k)).left_hold);
}

TEST(BandedSupervisor, TheNoiseEstimateSurvivesReset) {
  BandedSupervisor s(kCommon, banded(80 * kTs), kTs);
  s.reset(0.0);
  for (int k = 1; k <= 100; ++k) s.step(noisy(0.0, k));
  ASSERT_EQ(s.state(), SupervisorState::kHold);
  s.reset(0.0);
  int entered = -1;
  for (int k = 1; k <= 100 && entered < 0; ++k)
    if (s.step(noisy(0.0, 101 + k)).entered_hold) entered = k;
  EXPECT_EQ(entered, kNp);  // no second wait for the noise window
}

TEST(BandedSupervisor, AHeldOffsetBeyondOffsetSigmasEndsTheHoldAfterTpAndNr) {
  // 0.3 % = 1.24 sigma, inside the exit band (1.5 sigma): held for good by the
  // bands, ended by the mean of the HOLD once it spans N_P scans.
  BandedParams b = banded();
  b.offset_sigmas = 1.0;
  BandedSupervisor s(kCommon, b, kTs);
  s.reset(0.0);
  int k = 1;
  for (; k <= kNp; ++k) s.step(noisy(0.0, k));
  ASSERT_EQ(s.state(), SupervisorState::kHold);
  int left = -1;
  for (int i = 1; i <= 200 && left < 0; ++i, ++k)
    if (s.step(noisy(0.3, k)).left_hold) left = i;
  EXPECT_EQ(left, kNp + 4 - 1);
  // 0.2 % = 0.83 sigma stays held.
  b.offset_sigmas = 1.0;
  BandedSupervisor t(kCommon, b, kTs);
  t.reset(0.0);
  for (k = 1; k <= kNp; ++k) t.step(noisy(0.0, k));
  ASSERT_EQ(t.state(), SupervisorState::kHold);
  for (int i = 0; i < 2000; ++i, ++k)
    ASSERT_EQ(t.step(noisy(0.2, k)).state, SupervisorState::kHold) << "scan " << k;
}

// The entry's quarter test: offset_sigmas 0.75 with bands 1 / 1.5 gives a
// limit of 0.75 * 1 / 1.5 = 0.5 sigma = 0.121 % on each quarter's mean (10
// scans; the alternation cancels in each, so each mean is m), well inside the
// entry band (1 sigma = 0.242 %) that ef must keep.
BandedParams quarter_test() {
  BandedParams b = banded();
  b.offset_sigmas = 0.75;
  return b;
}

// The scan HOLD is entered at for a steady e = m (+- the alternation), or -1.
int entry_scan(double m, const BandedParams& b) {
  BandedSupervisor s(kCommon, b, kTs);
  s.reset(m);
  for (int k = 1; k <= 400; ++k)
    if (s.step(noisy(m, k)).entered_hold) return k;
  return -1;
}

TEST(BandedSupervisor, EntryNeedsEveryQuarterMeanWithinTheNarrowedOffsetBand) {
  // Without the quarter test (offset_sigmas 20: limit 13 sigma) every one of
  // these is held once ef's start-up ripple has settled into the entry band.
  for (const double m : {0.11, -0.11, 0.13, -0.13}) {
    const int reference = entry_scan(m, banded());
    ASSERT_GE(reference, kNp) << "m " << m;
    ASSERT_LE(reference, kNp + 4) << "m " << m;
    const int entered = entry_scan(m, quarter_test());
    if (std::fabs(m) < 0.121) {
      EXPECT_EQ(entered, reference) << "m " << m;
    } else {
      EXPECT_EQ(entered, -1) << "m " << m;
    }
  }
}

TEST(BandedSupervisor, APvStillMovingInTheNewestQuarterIsNotHeld) {
  // delta1 so large that every scan is calm: 30 scans on set point, then the
  // PV starts to move (e falls 0.025 % per scan from scan 31). At scan 40 ef,
  // lagging, is still inside the entry band, but the newest quarter averages
  // -0.1375 %, beyond 0.121 %, so the HOLD the ef tests allow is refused. (The
  // ramp's kink is one residual of the noise window's eight: sigma stays.)
  SupervisorParams c = kCommon;
  c.delta1 = 1000;
  BandedParams b = quarter_test();
  BandedSupervisor s(c, b, kTs);
  s.reset(0.0);
  for (int k = 1; k <= kNp; ++k) {
    const double ramp = k > 30 ? -0.025 * (k - 30) : 0.0;
    const auto out = s.step(noisy(ramp, k));
    ASSERT_FALSE(out.entered_hold) << "scan " << k;
  }
  EXPECT_NEAR(s.sigma(), kSigma, 1e-12);
  EXPECT_LT(std::fabs(s.filtered_error()), s.entry_band());
  // Without the quarter test (offset_sigmas 20) the same ramp is held on
  // scan 40, and so is the window without the ramp with it.
  for (const bool ramp : {true, false}) {
    BandedSupervisor t(c, ramp ? banded() : b, kTs);
    t.reset(0.0);
    int entered = -1;
    for (int k = 1; k <= kNp && entered < 0; ++k)
      if (t.step(noisy(ramp && k > 30 ? -0.025 * (k - 30) : 0.0, k)).entered_hold) entered = k;
    EXPECT_EQ(entered, kNp) << (ramp ? "ramp, no quarter test" : "no ramp");
  }
}

TEST(BandedSupervisor, ObservedWindowsLetEngageHoldOnTheFirstScan) {
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.0);
  int k = 1;
  for (; k <= 2 * kNp; ++k) s.observe(noisy(0.0, k));
  EXPECT_EQ(s.state(), SupervisorState::kCompensating);  // watching never holds
  s.engage();
  EXPECT_TRUE(s.step(noisy(0.0, k)).entered_hold);
  // reset() instead starts the windows empty: a full TP again.
  s.reset(0.0);
  int entered = -1;
  for (int i = 1; i <= 100 && entered < 0; ++i)
    if (s.step(noisy(0.0, ++k)).entered_hold) entered = i;
  EXPECT_EQ(entered, kNp);
}

TEST(BandedSupervisor, NonFiniteErrorChangesNothing) {
  BandedSupervisor s(kCommon, banded(), kTs);
  s.reset(0.0);
  for (int k = 1; k < kNp; ++k) s.step(noisy(0.0, k));
  for (int k = 0; k < 10; ++k) ASSERT_EQ(s.step(kNaN).state, SupervisorState::kCompensating);
  EXPECT_TRUE(s.step(noisy(0.0, kNp)).entered_hold);
}

}  // namespace
}  // namespace stiction::control
