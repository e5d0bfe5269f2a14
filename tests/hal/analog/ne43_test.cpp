// NAMUR NE43 bands at every edge, and the confirmation timer.
#include "hal/analog/ne43.hpp"
#include "common/numeric.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

namespace stiction::hal::analog {
namespace {

struct BandCase {
  double ma;
  Ne43Band band;
};

TEST(Ne43, EveryBandEdge) {
  const BandCase cases[] = {
      {0.0, Ne43Band::kFailureLow},     {2.0, Ne43Band::kFailureLow},  // wire break
      {3.59, Ne43Band::kFailureLow},    {3.6, Ne43Band::kFailureLow},  // at 3.6: failure
      {3.6001, Ne43Band::kBelowRange},  {3.7, Ne43Band::kBelowRange},
      {3.7999, Ne43Band::kBelowRange},  {3.8, Ne43Band::kSaturatedLow},  // at 3.8: valid
      {3.9, Ne43Band::kSaturatedLow},   {3.9999, Ne43Band::kSaturatedLow},
      {4.0, Ne43Band::kMeasurement},    {12.0, Ne43Band::kMeasurement},
      {20.0, Ne43Band::kMeasurement},   {20.0001, Ne43Band::kSaturatedHigh},
      {20.5, Ne43Band::kSaturatedHigh},  // at 20.5: valid
      {20.5001, Ne43Band::kAboveRange}, {20.9999, Ne43Band::kAboveRange},
      {21.0, Ne43Band::kFailureHigh},  // at 21.0: failure
      {21.01, Ne43Band::kFailureHigh},  {24.0, Ne43Band::kFailureHigh},
      {-1.0, Ne43Band::kFailureLow},
  };
  for (const BandCase& c : cases)
    EXPECT_EQ(classify_ne43(c.ma), c.band) << c.ma << " mA: " << to_string(classify_ne43(c.ma));
  EXPECT_EQ(classify_ne43(kNaN), Ne43Band::kNotANumber);
  EXPECT_EQ(classify_ne43(std::numeric_limits<double>::infinity()), Ne43Band::kNotANumber);
}

TEST(Ne43, EdgesHoldAfterScaleArithmetic) {
  // 21.0 mA on a channel with 0.07 uA per LSB: 300000 * 7e-5 is
  // 20.999999999999996, not 21.0, but it is the 21.0 mA edge: failure.
  const double raw = 300000, scale = 7e-5;
  ASSERT_LT(raw * scale, 21.0);
  EXPECT_EQ(classify_ne43(raw * scale), Ne43Band::kFailureHigh);
  EXPECT_EQ(classify_ne43(std::nextafter(3.6, 4.0)), Ne43Band::kFailureLow);
  EXPECT_EQ(classify_ne43(std::nextafter(3.8, 0.0)), Ne43Band::kSaturatedLow);
  EXPECT_EQ(classify_ne43(std::nextafter(20.5, 30.0)), Ne43Band::kSaturatedHigh);
  EXPECT_EQ(classify_ne43(std::nextafter(21.0, 0.0)), Ne43Band::kFailureHigh);
  EXPECT_EQ(classify_ne43(3.6 + 2e-6), Ne43Band::kBelowRange);  // beyond the 1 nA tolerance
}

TEST(Ne43, FailureAndFlaggedBands) {
  for (Ne43Band b : {Ne43Band::kFailureLow, Ne43Band::kFailureHigh}) EXPECT_TRUE(is_failure(b));
  for (Ne43Band b : {Ne43Band::kBelowRange, Ne43Band::kSaturatedLow, Ne43Band::kMeasurement,
                     Ne43Band::kSaturatedHigh, Ne43Band::kAboveRange, Ne43Band::kNotANumber})
    EXPECT_FALSE(is_failure(b)) << to_string(b);
  EXPECT_TRUE(is_flagged(Ne43Band::kBelowRange));
  EXPECT_TRUE(is_flagged(Ne43Band::kAboveRange));
  EXPECT_FALSE(is_flagged(Ne43Band::kSaturatedLow));
  EXPECT_FALSE(is_flagged(Ne43Band::kSaturatedHigh));
}

constexpr std::int64_t kScan = 100'000'000;  // 0.1 s

TEST(Ne43Confirmation, ZeroIsAFaultOnTheFirstFailingScan) {
  Ne43Confirmation c(0.0, 0.1);
  EXPECT_EQ(c.confirm_scans(), 0);
  EXPECT_EQ(c.step(false, kScan), Ne43Verdict::kValid);
  EXPECT_EQ(c.step(true, 2 * kScan), Ne43Verdict::kFault);
  EXPECT_EQ(c.step(true, 3 * kScan), Ne43Verdict::kFault);
  EXPECT_EQ(c.step(false, 4 * kScan), Ne43Verdict::kValid);
}

TEST(Ne43Confirmation, ConfirmsExactlyAfterTheTime) {
  Ne43Confirmation c(0.5, 0.1);
  EXPECT_EQ(c.confirm_scans(), 5);
  std::int64_t t = 1'000'000'000;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming) << k;
  // The sixth failing scan is 0.5 s after the first: the fault.
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kFault);
  EXPECT_EQ(c.failing_scans(), 6);
}

TEST(Ne43Confirmation, NotAMultipleOfTheScanRoundsUp) {
  Ne43Confirmation c(0.25, 0.1);  // declared at the first scan >= 0.25 s: 0.3 s
  EXPECT_EQ(c.confirm_scans(), 3);
  std::int64_t t = 0;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming);
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kFault);
}

TEST(Ne43Confirmation, AValidSampleRestartsTheTimer) {
  Ne43Confirmation c(0.3, 0.1);
  std::int64_t t = 0;
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming);
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming);
  EXPECT_EQ(c.step(false, t += kScan), Ne43Verdict::kValid);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming);
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kFault);
}

TEST(Ne43Confirmation, ALateScanThreadCannotDelayTheFault) {
  Ne43Confirmation c(0.5, 0.1);
  std::int64_t t = 0;
  EXPECT_EQ(c.step(true, t), Ne43Verdict::kConfirming);
  EXPECT_EQ(c.step(true, t += kScan), Ne43Verdict::kConfirming);
  // The scan thread stalled for 0.45 s: by the clock the failure has lasted 0.55 s.
  EXPECT_EQ(c.step(true, t += 450'000'000), Ne43Verdict::kFault);
}

TEST(Ne43Confirmation, ScansOnTimeWithJitterConfirmByCount) {
  // Wake-up jitter of a few ms must not move the fault by a scan.
  Ne43Confirmation c(0.5, 0.1);
  const std::int64_t jitter[] = {3'000'000, 0, 1'000'000, 0, 2'000'000, 9'000'000};
  std::int64_t base = 0;
  Ne43Verdict last = Ne43Verdict::kValid;
  int confirming = 0;
  for (std::int64_t j : jitter) {
    last = c.step(true, (base += kScan) + j);
    confirming += last == Ne43Verdict::kConfirming;
  }
  EXPECT_EQ(confirming, 5);
  EXPECT_EQ(last, Ne43Verdict::kFault);
}

}  // namespace
}  // namespace stiction::hal::analog
