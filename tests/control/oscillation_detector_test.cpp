#include "control/oscillation_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace stiction::control {
namespace {

constexpr double kTs = 0.05;

TEST(OscillationDetector, MeasuresTheLimitCyclePeriodThroughNoise) {
  OscillationDetector d(OscillationDetectorParams{}, kTs);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int k = 0; k < 2000; ++k) {  // 100 s
    const double t = k * kTs;
    d.step(2.0 * std::sin(2 * std::numbers::pi * t / 3.4) + noise(rng));
  }
  ASSERT_TRUE(d.oscillating());
  EXPECT_NEAR(d.period(), 3.4, 0.034);
  EXPECT_NEAR(d.frequency_hz(), 1 / 3.4, 0.003);
}

TEST(OscillationDetector, NoiseAloneIsNeverAnOscillation) {
  // With hysteresis alone, noise of sigma 0.2 passed as "regular" about once a
  // minute (a stuck loop then got a 1.4 s "limit cycle"); the mean-|e| test stops it.
  OscillationDetector d(OscillationDetectorParams{}, kTs);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  int flagged = 0;
  for (int k = 0; k < 200000; ++k) {  // 10,000 s
    d.step(noise(rng));
    flagged += d.oscillating();
  }
  EXPECT_EQ(flagged, 0);
  OscillationDetectorParams no_amplitude_test;
  no_amplitude_test.min_mean_error = 0.0;
  OscillationDetector h(no_amplitude_test, kTs);
  flagged = 0;
  for (int k = 0; k < 200000; ++k) {
    h.step(noise(rng));
    flagged += h.oscillating();
  }
  EXPECT_GT(flagged, 0);  // the failure the amplitude test exists for
}

TEST(OscillationDetector, SmallOscillationBelowTheAmplitudeTestIsIgnored) {
  OscillationDetectorParams p;
  OscillationDetector d(p, kTs);
  // A clean 0.4 % sine: mean |e| = 0.25 < 0.3.
  for (int k = 0; k < 4000; ++k) d.step(0.4 * std::sin(2 * std::numbers::pi * k * kTs / 5.0));
  EXPECT_FALSE(d.oscillating());
  p.min_mean_error = 0.2;
  OscillationDetector lower(p, kTs);
  for (int k = 0; k < 4000; ++k) lower.step(0.4 * std::sin(2 * std::numbers::pi * k * kTs / 5.0));
  EXPECT_TRUE(lower.oscillating());
  EXPECT_NEAR(lower.period(), 5.0, 0.01);
}

TEST(OscillationDetector, NeedsTheConfiguredNumberOfCycles) {
  OscillationDetectorParams p;
  p.cycles = 4;
  OscillationDetector d(p, kTs);
  // Square wave of period 2 s (40 scans): upward crossings every 2 s.
  int k = 0;
  auto run_until = [&](double t_end) {
    for (; k * kTs < t_end; ++k) d.step(((k / 20) % 2 == 0) ? -1.0 : 1.0);
  };
  run_until(8.5);  // crossings at 1, 3, 5, 7 s: 3 periods
  EXPECT_FALSE(d.oscillating());
  run_until(10.0);  // the fifth crossing at 9 s: 4 periods
  EXPECT_TRUE(d.oscillating());
  EXPECT_NEAR(d.period(), 2.0, 1e-9);
}

TEST(OscillationDetector, IrregularCrossingsAreRejected) {
  OscillationDetector d(OscillationDetectorParams{}, kTs);
  const double periods[] = {1.0, 4.0, 1.0, 4.0, 1.0, 4.0, 1.0, 4.0};
  double t0 = 0.0;
  int k = 0;
  for (double T : periods) {
    // Low for 0.5 s, then high: upward crossings are T apart.
    for (; k * kTs < t0 + T; ++k) d.step((k * kTs - t0) < 0.5 ? -1.0 : 1.0);
    t0 += T;
  }
  EXPECT_FALSE(d.oscillating());
  EXPECT_GT(d.period_cv(), 0.25);
}

}  // namespace
}  // namespace stiction::control
