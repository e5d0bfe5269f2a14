// Valve physics: breakaway thresholds, slip jump, friction-free limit, stops.
#include "sim/karnopp_valve.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

namespace stiction::sim {
namespace {

// Advance `seconds` in plant steps of 1 ms with OP held.
void hold(KarnoppValve& valve, double op, double seconds) {
  const long n = std::lround(seconds / 1e-3);
  for (long i = 0; i < n; ++i) valve.advance(op, 1e-3);
}

TEST(ValveParams, Table1FrictionForces) {
  const ValveParams p;
  EXPECT_FALSE(p.validate());
  EXPECT_NEAR(p.fs(), 533.8, 0.05);  // Table 1: Fs = 533 N
  EXPECT_NEAR(p.fc(), 320.3, 0.05);  // Table 1: Fc = 320 N
}

TEST(ValveParams, RejectsWhatTheModelCannotTake) {
  ValveParams p;
  p.viscous = 500.0;  // underdamped: 500^2 < 4 m k
  EXPECT_STREQ(p.validate().key, "viscous");
  p = ValveParams{};
  p.j = 5.0;
  p.s = 4.0;
  EXPECT_STREQ(p.validate().key, "s");
  p = ValveParams{};
  p.s = 100.0;
  EXPECT_STREQ(p.validate().key, "s");
  p = ValveParams{};
  p.j = -1.0;
  EXPECT_STREQ(p.validate().key, "j");
  p = ValveParams{};
  p.mass = std::nan("");
  EXPECT_STREQ(p.validate().key, "mass");
  p = ValveParams{};
  p.substep = 0.0;
  EXPECT_STREQ(p.validate().key, "substep");
  p = ValveParams{};
  p.s = 0.0;
  p.j = 0.0;  // frictionless is allowed
  EXPECT_FALSE(p.validate());
}

TEST(KarnoppValve, StartsClosedAndStuck) {
  const KarnoppValve valve{ValveParams{}};
  EXPECT_EQ(valve.position(), 0.0);
  EXPECT_EQ(valve.velocity(), 0.0);
  EXPECT_TRUE(valve.stuck());
}

// From rest in balance (F = 0) the stem breaks away once |F| > Fs, an OP step of
// (S + J)/2 = 10 % for Table 1.
TEST(KarnoppValve, NoMotionBelowBreakawayFromBalance) {
  KarnoppValve valve{ValveParams{}};
  for (const double step : {9.9, -9.9, 5.0, -0.5}) {
    valve.reset(50.0);
    const double mean = valve.advance(50.0 + step, 2.0);
    EXPECT_EQ(valve.position(), 50.0) << step;
    EXPECT_EQ(mean, 50.0) << step;
    EXPECT_TRUE(valve.stuck());
    EXPECT_EQ(valve.breakaways(), 0);
    EXPECT_EQ(valve.rk4_steps(), 0);  // the stuck case is O(1)
  }
  for (const double step : {10.1, -10.1}) {
    valve.reset(50.0);
    valve.advance(50.0 + step, 2.0);
    EXPECT_GT(std::fabs(valve.position() - 50.0), 0.01) << step;
    EXPECT_EQ(valve.breakaways(), 1);
  }
}

// After a slide the stem sticks with F close to Fc: moving on takes J more, moving
// back takes S (16.07 % measured, the slow-pole residual adds 0.07 %).
TEST(KarnoppValve, AfterASlideOnNeedsJBackNeedsS) {
  KarnoppValve valve{ValveParams{}};
  const auto slid = [&] {
    valve.reset(50.0);
    hold(valve, 65.0, 2.0);
    ASSERT_TRUE(valve.stuck());
    // x_eq of the slide is 65 - Fc/k = 59 %; the stem stops short of it.
    EXPECT_NEAR(valve.position(), 65.0 - 6.0 - 0.065, 0.01);
  };
  const struct {
    double op;
    bool moves;
  } cases[] = {{68.9, false}, {69.1, true}, {49.0, false}, {48.8, true}};
  for (const auto& c : cases) {
    slid();
    const double before = valve.position();
    hold(valve, c.op, 1.0);
    EXPECT_EQ(valve.position() != before, c.moves) << c.op;
    EXPECT_EQ(valve.breakaways(), c.moves ? 2 : 1) << c.op;
  }
}

// The slip jump from balance: breakaway at Fs, slide with Fc, so the stem stops
// near x_eq = OP - Fc/k, i.e. (Fs - Fc)/k = J (minus the residual) past the
// balance point plus the OP step beyond breakaway.
TEST(KarnoppValve, SlipJumpIsJ) {
  KarnoppValve valve{ValveParams{}};
  valve.reset(50.0);
  hold(valve, 60.01, 2.0);
  EXPECT_TRUE(valve.stuck());
  EXPECT_NEAR(valve.position() - 50.0, 4.0, 0.1);
}

// With s = 0.01 %, j = 0 the friction is 0.27 N, so the stem is (almost) the
// linear mass-spring-damper m x'' + Fv x' + k x = F_in - Fc, overdamped with roots
// r1 ~ -10.5 and r2 ~ -3663 1/s: from rest y(t) = y0 (r2 e^{r1 t} - r1 e^{r2 t})/(r2 - r1),
// close to a first-order lag with time constant Fv/k = 0.095 s.
TEST(KarnoppValve, FrictionFreeLimitIsTheOverdampedLag) {
  ValveParams p;
  p.s = 0.01;
  p.j = 0.0;
  ASSERT_FALSE(p.validate());
  KarnoppValve valve(p);
  const double m = p.mass, k = p.spring, fv = p.viscous;
  const double disc = std::sqrt(fv * fv - 4 * m * k);
  const double r1 = (-fv + disc) / (2 * m), r2 = (-fv - disc) / (2 * m);
  const double target = 50.0 - 100.0 * p.fc() / (k * p.stroke);  // % of span
  const auto analytic = [&](double t) {
    return target * (1.0 - (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1));
  };
  valve.reset(0.0);
  double t = 0.0;
  double worst = 0.0;
  // 0.8 s in 1 ms steps; by about 1 s v is down to DV and the stem sticks.
  for (int i = 0; i < 800; ++i) {
    valve.advance(50.0, 1e-3);
    t += 1e-3;
    worst = std::max(worst, std::fabs(valve.position() - analytic(t)));
  }
  EXPECT_LT(worst, 1e-7);  // % of span
  // The time constant: 63.2 % of the way at t = Fv/k (0.1 % off: the fast root).
  valve.reset(0.0);
  valve.advance(50.0, fv / k);
  EXPECT_NEAR(valve.position() / target, 1.0 - std::exp(-1.0), 1e-3);
  // Settles at OP (within Fs/k) and sticks.
  valve.advance(50.0, 2.0);
  EXPECT_TRUE(valve.stuck());
  EXPECT_NEAR(valve.position(), 50.0, 0.01);
  EXPECT_LE(valve.position(), 50.0);
}

// Without Coulomb/Stribeck friction at the edge the J = 0 valve must not chatter
// at the band edge: it glides and sticks within a handful of steps.
TEST(KarnoppValve, ZeroJumpSticksWithoutChatter) {
  ValveParams p;
  p.s = 12.0;
  p.j = 0.0;
  KarnoppValve valve(p);
  valve.reset(50.0);
  hold(valve, 60.0, 2.0);  // Fs = 6 %: moves
  EXPECT_TRUE(valve.stuck());
  EXPECT_NEAR(valve.position(), 54.0, 0.01);  // x_eq = OP - Fc/k, no jump past it
  EXPECT_LT(valve.rk4_steps(), 10000);
}

TEST(KarnoppValve, ReversalWhileSlippingPassesThroughTheBand) {
  KarnoppValve valve{ValveParams{}};
  valve.reset(50.0);
  hold(valve, 90.0, 0.02);  // moving up fast
  ASSERT_GT(valve.velocity(), 0.1);
  hold(valve, 10.0, 2.0);  // reversed hard: through v = 0 without sticking
  EXPECT_EQ(valve.breakaways(), 1);
  EXPECT_TRUE(valve.stuck());
  EXPECT_NEAR(valve.position(), 10.0 + 6.0 + 0.065, 0.02);
}

TEST(KarnoppValve, StopsAndClamps) {
  ValveParams p;
  p.s = 0.01;
  p.j = 0.0;
  KarnoppValve valve(p);
  valve.reset(150.0);
  EXPECT_EQ(valve.position(), 100.0);
  valve.reset(-5.0);
  EXPECT_EQ(valve.position(), 0.0);
  // OP is clamped to [0, 100]: 150 % drives like 100 %, never past the top.
  KarnoppValve twin(p);
  double top = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double mean = valve.advance(150.0, 1e-3);
    twin.advance(100.0, 1e-3);
    EXPECT_LE(mean, 100.0);
    top = std::max(top, valve.position());
  }
  EXPECT_EQ(valve.op(), 100.0);
  EXPECT_EQ(valve.position(), twin.position());
  EXPECT_LE(top, 100.0);
  EXPECT_GT(top, 99.99);
  // And -50 % like 0 %: back down to the closed stop's neighbourhood, not past it.
  hold(valve, -50.0, 3.0);
  EXPECT_EQ(valve.op(), 0.0);
  EXPECT_GE(valve.position(), 0.0);
  EXPECT_LT(valve.position(), 0.01);
  // At the closed stop with OP = 0 the net force is 0: it stays.
  valve.reset(0.0);
  valve.advance(0.0, 10.0);
  EXPECT_EQ(valve.position(), 0.0);
  // The Table 1 valve leaves the closed stop only above Fs, OP > 10 %.
  KarnoppValve table1{ValveParams{}};
  table1.advance(9.99, 1.0);
  EXPECT_EQ(table1.position(), 0.0);
  table1.advance(10.5, 1.0);
  EXPECT_GT(table1.position(), 0.0);
}

TEST(KarnoppValve, MeanPositionIsTheTimeAverage) {
  KarnoppValve coarse{ValveParams{}};
  KarnoppValve fine{ValveParams{}};
  coarse.reset(50.0);
  fine.reset(50.0);
  // Right after breakaway, the fastest part of the slide.
  const double mean = coarse.advance(70.0, 0.01);
  double sum = 0.0;
  double last = fine.position();
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    fine.advance(70.0, 0.01 / n);
    sum += 0.5 * (last + fine.position());  // trapezoid over each micro-step
    last = fine.position();
  }
  EXPECT_NEAR(mean, sum / n, 1e-4);
  EXPECT_NEAR(coarse.position(), fine.position(), 1e-6);
  EXPECT_GT(coarse.position() - 50.0, 1.0);
}

TEST(KarnoppValve, NonFiniteInputsNeverEnterState) {
  KarnoppValve a{ValveParams{}};
  KarnoppValve b{ValveParams{}};
  a.advance(65.0, 0.1);
  b.advance(65.0, 0.1);
  a.advance(std::nan(""), 0.5);  // holds OP 65
  b.advance(65.0, 0.5);
  EXPECT_EQ(a.position(), b.position());
  EXPECT_EQ(a.op(), 65.0);
  const double before = a.position();
  EXPECT_EQ(a.advance(10.0, std::nan("")), before);
  EXPECT_EQ(a.advance(10.0, -1.0), before);
  EXPECT_EQ(a.advance(10.0, std::numeric_limits<double>::infinity()), before);
  EXPECT_EQ(a.position(), before);
  EXPECT_TRUE(std::isfinite(a.velocity()));
}

TEST(KarnoppValve, PressureIsActuatorForceOverArea) {
  const ValveParams p;
  KarnoppValve valve(p);
  valve.advance(50.0, 1e-3);
  EXPECT_DOUBLE_EQ(valve.pressure(), p.spring * p.stroke * 0.5 / p.area);  // ~41 kPa
}

}  // namespace
}  // namespace stiction::sim
