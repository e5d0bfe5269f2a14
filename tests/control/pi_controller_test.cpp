#include "control/pi_controller.hpp"
#include "common/numeric.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

namespace stiction::control {
namespace {

constexpr double kTs = 0.05;
const PiParams kPaper{1.74, 1.14, 0.0, 100.0};

TEST(PiController, ValidateNamesTheKey) {
  EXPECT_FALSE(kPaper.validate(kTs));
  EXPECT_STREQ((PiParams{0.0, 1.0, 0, 100}.validate(kTs).key), "kc");
  EXPECT_STREQ((PiParams{1.0, -1.0, 0, 100}.validate(kTs).key), "ti");
  EXPECT_STREQ((PiParams{1.0, 1.0, 50, 40}.validate(kTs).key), "out_max");
}

TEST(PiController, UnitStepMatchesTheExactDiscreteResponse) {
  PiController pi(kPaper, kTs);
  pi.reset(0.0);
  for (int k = 0; k < 200; ++k) {
    const double expected = 1.74 * (1.0 + (k + 1) * kTs / 1.14);  // u(k) = Kc (1 + (k+1) Ts/Ti)
    ASSERT_NEAR(pi.step(1.0), expected, 1e-12) << "scan " << k;
  }
}

TEST(PiController, ErrorSequenceMatchesTheDifferenceEquation) {
  // u(k) = Kc e(k) + sum_{j<=k} Kc Ts/Ti e(j), from reset(20).
  PiController pi(kPaper, kTs);
  pi.reset(20.0);
  const double e[] = {3.0, -1.0, 0.5, 0.0, 2.0, -4.0};
  double sum = 20.0;
  for (double ek : e) {
    sum += 1.74 * kTs / 1.14 * ek;
    EXPECT_NEAR(pi.step(ek), 1.74 * ek + sum, 1e-12);
  }
}

TEST(PiController, AntiWindupFreezesTheIntegratorAtTheLimit) {
  PiController pi(kPaper, kTs);
  pi.reset(50.0);
  int k_sat = -1;
  for (int k = 0; k < 200 && k_sat < 0; ++k)
    if (pi.step(10.0) == 100.0) k_sat = k;
  ASSERT_GE(k_sat, 0);
  const double i_sat = pi.integrator();
  EXPECT_NEAR(i_sat, 100.0 - 1.74 * 10.0, 1e-12);  // integrated up to the limit, no further
  for (int k = 0; k < 10000; ++k) ASSERT_EQ(pi.step(10.0), 100.0);
  EXPECT_EQ(pi.integrator(), i_sat);  // no growth while saturated
  // First scan with the error reversed leaves the limit at once.
  const double u = pi.step(-1.0);
  EXPECT_NEAR(u, -1.74 + i_sat - 1.74 * kTs / 1.14, 1e-12);
  EXPECT_LT(u, 100.0);
}

TEST(PiController, IntegratesBackOutOfTheLimitWhenErrorOpposes) {
  // Saturated high by a large P term while e < 0 is impossible; saturated low with e > 0
  // must still integrate (the error pulls it out).
  PiController pi(kPaper, kTs);
  pi.reset(0.0);
  EXPECT_EQ(pi.step(-5.0), 0.0);
  const double i0 = pi.integrator();
  pi.step(0.1);
  EXPECT_NEAR(pi.integrator(), i0 + 1.74 * kTs / 1.14 * 0.1, 1e-12);
}

TEST(PiController, BumplessReturnFromHold) {
  PiController pi(kPaper, kTs);
  pi.reset(30.0);
  for (int k = 0; k < 20; ++k) pi.step(2.0);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(pi.track(40.0, 3.0), 40.0);  // held exactly
  const double u = pi.step(3.5);
  EXPECT_NEAR(u, 40.0 + 1.74 * (3.5 - 3.0) + 1.74 * kTs / 1.14 * 3.5, 1e-12);
}

TEST(PiController, RetuneKeepsTheOutput) {
  PiController pi(kPaper, kTs);
  pi.reset(30.0);
  for (int k = 0; k < 10; ++k) pi.step(1.0);
  const double u0 = pi.output();
  pi.retune(PiParams{3.0, 0.5, 0.0, 100.0});
  EXPECT_EQ(pi.output(), u0);
  // Next scan with the same error moves only by the new integral increment.
  EXPECT_NEAR(pi.step(1.0), u0 + 3.0 * kTs / 0.5 * 1.0, 1e-12);
}

TEST(PiController, NonFiniteInputsNeverEnterTheState) {
  PiController a(kPaper, kTs);
  PiController b(kPaper, kTs);
  a.reset(10.0);
  b.reset(10.0);
  a.step(1.0);
  b.step(1.0);
  const double before = a.output();
  EXPECT_EQ(a.step(kNaN), before);
  EXPECT_EQ(a.step(std::numeric_limits<double>::infinity()), before);
  EXPECT_EQ(a.track(kNaN, 1.0), before);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a.step(0.7), b.step(0.7));
}

}  // namespace
}  // namespace stiction::control
