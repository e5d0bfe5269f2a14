#include "sim/measurement_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stiction::sim {
namespace {

TEST(MeasurementNoise, SameSeedSameSequence) {
  MeasurementNoise a(NoiseParams{0.2, 7});
  MeasurementNoise b(NoiseParams{0.2, 7});
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.sample(), b.sample()) << i;
}

TEST(MeasurementNoise, DifferentSeedsDiffer) {
  MeasurementNoise a(NoiseParams{0.2, 1});
  MeasurementNoise b(NoiseParams{0.2, 2});
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += a.sample() == b.sample();
  EXPECT_EQ(same, 0);
}

TEST(MeasurementNoise, ResetRestartsTheSequence) {
  MeasurementNoise a(NoiseParams{});
  double first[5];
  for (double& x : first) x = a.sample();
  a.sample();  // odd count: the polar method has a cached second value
  a.reset();
  for (const double x : first) EXPECT_EQ(a.sample(), x);
}

TEST(MeasurementNoise, StandardDeviationIsSigma) {
  for (const double sigma : {0.2, 1.5}) {
    MeasurementNoise n(NoiseParams{sigma, 3});
    double sum = 0.0, sum2 = 0.0;
    const int count = 100000;
    for (int i = 0; i < count; ++i) {
      const double x = n.sample();
      sum += x;
      sum2 += x * x;
    }
    const double mean = sum / count;
    const double sd = std::sqrt(sum2 / count - mean * mean);
    EXPECT_NEAR(sd, sigma, 0.02 * sigma) << sigma;
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(count)) << sigma;
  }
}

TEST(MeasurementNoise, ZeroSigmaIsExactlyZero) {
  MeasurementNoise n(NoiseParams{0.0, 1});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(n.sample(), 0.0);
}

TEST(NoiseParams, Validates) {
  EXPECT_FALSE(NoiseParams{}.validate());
  EXPECT_EQ(NoiseParams{}.sigma, 0.2);
  EXPECT_STREQ((NoiseParams{-0.1, 1}.validate().key), "sigma");
  EXPECT_STREQ((NoiseParams{std::nan(""), 1}.validate().key), "sigma");
}

}  // namespace
}  // namespace stiction::sim
