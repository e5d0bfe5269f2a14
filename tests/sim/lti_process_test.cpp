// The process: exact ZOH discretisation and dead time, against analytic responses.
#include "sim/lti_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace stiction::sim {
namespace {

// Unit step at t = 0 held for `steps` plant steps; worst |y_n - analytic(t_n)|.
double worst_step_error(const ProcessParams& p, double h, int steps,
                        const std::function<double(double)>& analytic) {
  LtiProcess proc(p, h);
  double worst = 0.0;
  for (int n = 1; n <= steps; ++n) {
    const double y = proc.step(1.0);
    worst = std::max(worst, std::fabs(y - analytic(n * h)));
  }
  return worst;
}

TEST(LtiProcess, FirstOrderStepIsExactAtEveryPlantStep) {
  const double k = 1.7, tau = 1.0, theta = 0.1, h = 1e-3;
  const auto analytic = [&](double t) {
    return t <= theta ? 0.0 : k * (1.0 - std::exp(-(t - theta) / tau));
  };
  EXPECT_LT(worst_step_error(ProcessParams::first_order(k, tau, theta), h, 8000, analytic), 1e-12);
  // The pilot plant, eq. 9.
  const auto pilot = [&](double t) { return t <= 0.05 ? 0.0 : 1.0 - std::exp(-(t - 0.05) / 0.6); };
  EXPECT_LT(worst_step_error(ProcessParams::first_order(1.0, 0.6, 0.05), h, 8000, pilot), 1e-12);
}

TEST(LtiProcess, DefaultIsPaperEquation5) {
  const ProcessParams p;
  ASSERT_EQ(p.order(), 1);
  EXPECT_EQ(p.a(0, 0), -1.0);
  EXPECT_EQ(p.b(0), 1.0);
  EXPECT_EQ(p.c(0), 1.0);
  EXPECT_EQ(p.d, 0.0);
  EXPECT_EQ(p.dead_time, 0.1);
  EXPECT_FALSE(p.validate(1e-3));
}

TEST(LtiProcess, WholeDeadTimeIsExact) {
  LtiProcess proc(ProcessParams::first_order(1.0, 1.0, 0.1), 1e-3);
  EXPECT_EQ(proc.delay_steps(), 100u);  // 0.1 / 1e-3 = 100.00000000000001 in binary
  EXPECT_EQ(proc.delay_fraction(), 0.0);
  for (int n = 1; n <= 100; ++n) EXPECT_EQ(proc.step(1.0), 0.0) << n;  // nothing until theta
  EXPECT_GT(proc.step(1.0), 0.0);
}

// A dead time between plant steps: the delayed input switches inside the step,
// and the two-part ZOH keeps the response exact (not interpolated).
TEST(LtiProcess, FractionalDeadTimeIsExactToo) {
  for (const double theta : {0.1234, 0.0375, 0.0004}) {
    const double h = theta == 0.0375 ? 0.01 : 1e-3;
    const auto analytic = [&](double t) {
      return t <= theta ? 0.0 : 2.0 * (1.0 - std::exp(-(t - theta) / 0.4));
    };
    EXPECT_LT(worst_step_error(ProcessParams::first_order(2.0, 0.4, theta), h, 3000, analytic),
              1e-12)
        << theta;
  }
  LtiProcess proc(ProcessParams::first_order(1.0, 1.0, 0.0375), 0.01);
  EXPECT_EQ(proc.delay_steps(), 3u);
  EXPECT_NEAR(proc.delay_fraction(), 0.75, 1e-12);
}

TEST(LtiProcess, SecondOrderMatchesAnalytic) {
  const double k = 1.3, t1 = 2.0, t2 = 0.5, theta = 0.05;
  const auto distinct = [&](double t) {
    if (t <= theta) return 0.0;
    const double s = t - theta;
    return k * (1.0 - (t1 * std::exp(-s / t1) - t2 * std::exp(-s / t2)) / (t1 - t2));
  };
  EXPECT_LT(worst_step_error(ProcessParams::second_order(k, t1, t2, theta), 1e-3, 10000, distinct),
            1e-12);
  const double tau = 0.7;
  const auto repeated = [&](double t) { return 1.0 - (1.0 + t / tau) * std::exp(-t / tau); };
  EXPECT_LT(worst_step_error(ProcessParams::second_order(1.0, tau, tau, 0.0), 1e-3, 6000, repeated),
            1e-12);
}

TEST(LtiProcess, IntegratingMatchesAnalytic) {
  const double k = 0.5, theta = 0.2;
  const auto ramp = [&](double t) { return t <= theta ? 0.0 : k * (t - theta); };
  EXPECT_LT(worst_step_error(ProcessParams::integrating(k, theta), 1e-3, 5000, ramp), 1e-11);
}

// Order 8, the largest: eight equal lags in series, y = 1 - e^{-t/tau} sum_{i<8} (t/tau)^i / i!.
TEST(LtiProcess, OrderEightChain) {
  const double tau = 0.3;
  ProcessMatrix a = ProcessMatrix::Zero(8, 8);
  ProcessColumn b = ProcessColumn::Zero(8);
  ProcessRow c = ProcessRow::Zero(8);
  for (int i = 0; i < 8; ++i) {
    a(i, i) = -1.0 / tau;
    if (i > 0) a(i, i - 1) = 1.0 / tau;
  }
  b(0) = 1.0 / tau;
  c(7) = 1.0;
  const ProcessParams p = ProcessParams::state_space(a, b, c, 0.0, 0.0);
  ASSERT_FALSE(p.validate(1e-3));
  EXPECT_EQ(p.order(), 8);
  const auto analytic = [&](double t) {
    double sum = 0.0, term = 1.0;
    for (int i = 0; i < 8; ++i) {
      sum += term;
      term *= (t / tau) / (i + 1);
    }
    return 1.0 - std::exp(-t / tau) * sum;
  };
  EXPECT_LT(worst_step_error(p, 1e-3, 10000, analytic), 1e-12);
  LtiProcess proc(p, 1e-3);
  EXPECT_EQ(proc.order(), 8);
}

TEST(LtiProcess, DirectFeedThroughUsesTheDelayedInput) {
  ProcessMatrix a(1, 1);
  ProcessColumn b(1);
  ProcessRow c(1);
  a(0, 0) = -1.0;
  b(0) = 1.0;
  c(0) = 1.0;
  LtiProcess proc(ProcessParams::state_space(a, b, c, 0.5, 0.002), 1e-3);
  EXPECT_EQ(proc.step(1.0), 0.0);
  EXPECT_EQ(proc.step(1.0), 0.0);
  EXPECT_NEAR(proc.step(1.0), 0.5 + (1.0 - std::exp(-1e-3)), 1e-15);
}

TEST(LtiProcess, ResetAndNonFiniteInput) {
  LtiProcess proc(ProcessParams{}, 1e-3);
  for (int n = 0; n < 1000; ++n) proc.step(3.0);
  const double y = proc.output();
  EXPECT_GT(y, 1.0);
  LtiProcess twin(ProcessParams{}, 1e-3);
  for (int n = 0; n < 1000; ++n) twin.step(3.0);
  proc.step(std::nan(""));  // the last finite input, 3, is held
  twin.step(3.0);
  EXPECT_EQ(proc.output(), twin.output());
  EXPECT_TRUE(proc.state().allFinite());
  proc.reset();
  EXPECT_EQ(proc.output(), 0.0);
  EXPECT_EQ(proc.state()(0), 0.0);
  for (int n = 0; n < 100; ++n) EXPECT_EQ(proc.step(5.0), 0.0);  // delay line emptied too
}

TEST(LtiProcess, LinearInTheInput) {
  LtiProcess one(ProcessParams::second_order(1.0, 1.0, 0.3, 0.07), 1e-3);
  LtiProcess two(ProcessParams::second_order(1.0, 1.0, 0.3, 0.07), 1e-3);
  for (int n = 0; n < 3000; ++n) {
    const double u = std::sin(0.01 * n) + (n % 700 < 350 ? 1.0 : -0.5);
    EXPECT_NEAR(two.step(2.0 * u), 2.0 * one.step(u), 1e-12);
  }
}

TEST(ProcessParams, RejectsBadMatrices) {
  ProcessParams p;
  EXPECT_STREQ(ProcessParams{}.validate(0.0).key, "step");
  p.a = ProcessMatrix(0, 0);
  EXPECT_STREQ(p.validate(1e-3).key, "a");
  p = ProcessParams{};
  p.a = ProcessMatrix::Zero(2, 2);
  EXPECT_STREQ(p.validate(1e-3).key, "b");
  p = ProcessParams{};
  p.c = ProcessRow::Zero(2);
  EXPECT_STREQ(p.validate(1e-3).key, "c");
  p = ProcessParams{};
  p.a(0, 0) = std::nan("");
  EXPECT_STREQ(p.validate(1e-3).key, "a");
  p = ProcessParams{};
  p.dead_time = -0.1;
  EXPECT_STREQ(p.validate(1e-3).key, "dead_time");
  p = ProcessParams{};
  p.a = ProcessMatrix::Zero(2, 3);
  EXPECT_STREQ(p.validate(1e-3).key, "a");

  p = ProcessParams{};
  p.b = ProcessColumn::Zero(3);
  try {
    LtiProcess bad(p, 1e-3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b"), std::string::npos) << e.what();
  }
  // e^(A h) overflows: rejected at construction, not at run time.
  EXPECT_THROW(LtiProcess(ProcessParams::first_order(1.0, -1e-6, 0.0), 1e-3),
               std::invalid_argument);
}

}  // namespace
}  // namespace stiction::sim
