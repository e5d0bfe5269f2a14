#include "control/reversal_counter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stiction::control {
namespace {

constexpr double kTs = 0.05;

TEST(ReversalCounter, CountsEachDirectionChangeOfATriangle) {
  ReversalCounter rc(ReversalCounterParams{2.0, 0.3}, kTs);
  rc.reset(50.0);
  // Triangle 50 -> 60 -> 40 -> 60 -> 40 at 1 %/scan... 4 legs, 3 reversals.
  double x = 50.0;
  const double targets[] = {60.0, 40.0, 60.0, 40.0};
  for (double target : targets) {
    while (std::fabs(x - target) > 1e-9) {
      x += (target > x ? 1.0 : -1.0) * 0.5;
      rc.step(x);
    }
  }
  for (int k = 0; k < 100; ++k) rc.step(x);  // settle
  EXPECT_EQ(rc.reversals(), 3);
}

TEST(ReversalCounter, DeadBandIgnoresSmallWiggles) {
  ReversalCounter rc(ReversalCounterParams{2.0, 0.3}, kTs);
  rc.reset(50.0);
  for (int k = 0; k < 400; ++k) rc.step(50.0 + 0.1 * std::sin(0.3 * k));
  EXPECT_EQ(rc.reversals(), 0);
}

TEST(ReversalCounter, FilterRingingAfterAJumpIsNotAReversal) {
  // A 5 % stem jump overshoots the filtered value by 4.3 % of 5 = 0.22 %,
  // inside the 0.3 % dead band.
  ReversalCounter rc(ReversalCounterParams{2.0, 0.3}, kTs);
  rc.reset(50.0);
  for (int k = 0; k < 200; ++k) rc.step(55.0);
  EXPECT_EQ(rc.reversals(), 0);
  // With no dead band, the same ringing counts (the paper's pure sign).
  ReversalCounter raw(ReversalCounterParams{2.0, 0.0}, kTs);
  raw.reset(50.0);
  for (int k = 0; k < 200; ++k) raw.step(55.0);
  EXPECT_GE(raw.reversals(), 1);
}

TEST(ReversalCounter, JumpsBackAndForthCountOncePerChange) {
  ReversalCounter rc(ReversalCounterParams{2.0, 0.3}, kTs);
  rc.reset(50.0);
  for (int cycle = 0; cycle < 10; ++cycle) {
    for (int k = 0; k < 40; ++k) rc.step(54.0);
    for (int k = 0; k < 40; ++k) rc.step(50.0);
  }
  EXPECT_EQ(rc.reversals(), 19);  // 20 legs
}

}  // namespace
}  // namespace stiction::control
