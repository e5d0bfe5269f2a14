// The assembled plant: initial state, coupling, load, noise, reset, no allocation.
#include "sim/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/pi_controller.hpp"
#include "support/allocation_counter.hpp"

namespace stiction::sim {
namespace {

PlantParams quiet() {
  PlantParams p;
  p.noise.sigma = 0.0;
  return p;
}

TEST(PlantParams, Validates) {
  const PlantParams p;
  EXPECT_FALSE(p.validate(0.05));
  EXPECT_FALSE(p.validate(0.1));
  EXPECT_FALSE(p.validate(1e-3));
  EXPECT_STREQ(p.validate(0.0525).key, "ts");  // not a whole number of plant steps
  EXPECT_STREQ(p.validate(5e-4).key, "ts");    // shorter than a plant step
  PlantParams q;
  q.step = 0.0;
  EXPECT_STREQ(q.validate(0.05).key, "step");
  q = PlantParams{};
  q.valve.j = 20.0;
  EXPECT_STREQ(q.validate(0.05).key, "s");
  q = PlantParams{};
  q.process.dead_time = -1.0;
  EXPECT_STREQ(q.validate(0.05).key, "dead_time");
  q = PlantParams{};
  q.noise.sigma = -1.0;
  EXPECT_STREQ(q.validate(0.05).key, "sigma");
}

TEST(Plant, StartsClosedAtRest) {
  Plant plant(quiet());
  EXPECT_EQ(plant.stem(), 0.0);
  EXPECT_EQ(plant.true_pv(), 0.0);
  EXPECT_EQ(plant.measure(), 0.0);
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.load(), 0.0);
  EXPECT_TRUE(plant.valve().stuck());
}

// Open loop: the stem breaks away from the closed stop above OP 10 %, the PV
// follows the stem through the 0.1 s dead time and the 1 s lag, and a load adds
// at the process input.
TEST(Plant, ValveDrivesTheProcessThroughTheDeadTime) {
  Plant plant(quiet());
  plant.advance(30.0, 0.1);  // the stem moves at once ...
  EXPECT_GT(plant.stem(), 5.0);
  EXPECT_EQ(plant.true_pv(), 0.0);  // ... the PV not before 0.1 s
  plant.advance(30.0, 0.05);
  EXPECT_GT(plant.true_pv(), 0.0);
  plant.advance(30.0, 20.0);
  EXPECT_TRUE(plant.valve().stuck());
  EXPECT_NEAR(plant.stem(), 30.0 - 6.0 - 0.065, 0.02);
  EXPECT_NEAR(plant.true_pv(), plant.stem(), 1e-6);  // gain 1, settled
  EXPECT_NEAR(plant.time(), 20.15, 1e-9);
  plant.set_load(2.5);
  plant.set_load(std::nan(""));  // ignored
  EXPECT_EQ(plant.load(), 2.5);
  plant.advance(30.0, 20.0);
  EXPECT_NEAR(plant.true_pv(), plant.stem() + 2.5, 1e-6);
}

TEST(Plant, ResetRepeatsARunExactly) {
  Plant plant(PlantParams{});  // with noise
  const auto run = [&] {
    double acc = 0.0;
    for (int k = 0; k < 400; ++k) {
      acc += plant.measure();
      plant.advance(k < 200 ? 40.0 : 15.0, 0.05);
    }
    return acc + plant.stem();
  };
  const double first = run();
  plant.set_load(3.0);
  plant.reset();
  EXPECT_EQ(plant.load(), 0.0);
  EXPECT_EQ(plant.stem(), 0.0);
  EXPECT_EQ(plant.true_pv(), 0.0);
  EXPECT_EQ(run(), first);
}

TEST(Plant, MeasurementNoiseIsOnThePvOnly) {
  Plant noisy(PlantParams{});
  Plant clean(quiet());
  double sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double m = noisy.measure();
    clean.measure();
    sum2 += (m - noisy.true_pv()) * (m - noisy.true_pv());
    noisy.advance(35.0, 0.05);
    clean.advance(35.0, 0.05);
    ASSERT_EQ(noisy.true_pv(), clean.true_pv());  // noise never enters the process
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.006);
}

// The real-time path: 10,000 scans of advance + measure (with a PI in the loop,
// so the valve sticks, breaks away and slides) never touch the heap.
TEST(Plant, AdvanceAndMeasureAllocateNothing) {
  Plant plant(PlantParams{});
  control::PiController pi(control::PiParams{}, 0.05);
  pi.reset(0.0);
  double sp = 50.0;
  const stiction::test::AllocationScope scope;
  for (int k = 0; k < 10000; ++k) {
    if (k == 5000) sp = 55.0;
    if (k == 7000) plant.set_load(2.5);
    const double op = pi.step(sp - plant.measure());
    plant.advance(op, 0.05);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GT(plant.valve().breakaways(), 20);  // it did move: the slow paths ran
  EXPECT_GT(plant.valve().rk4_steps(), 1000);
}

}  // namespace
}  // namespace stiction::sim
