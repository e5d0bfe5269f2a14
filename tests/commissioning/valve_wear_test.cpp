// A valve whose S grows during the run: the auto mode commissions itself on the
// healthy valve, a later probe finds the worn S and re-commissions, and the NAMUR
// NE107 status follows (function check while testing, good, then out of
// specification once the worn S is estimated; function check again at each
// probe, every 300 s).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "commissioning/auto_loop.hpp"
#include "commissioning/valve_health.hpp"
#include "config/experiment.hpp"
#include "sim/plant.hpp"

namespace stiction::commissioning {
namespace {

struct Change {
  double t;
  Ne107 status;
  HealthReason reason;
};

struct WearRun {
  std::vector<Change> changes;  // every NE107 change, in order
  std::vector<std::string> events;
  int commissionings_before = 0;                  // handovers before the wear
  diagnosis::CompensationProposal before, after;  // the proposal in force at wear / end
  HealthStatus health;
};

constexpr double kWearAt = 700.0;  // s
constexpr double kEnd = 1600.0;    // s

// schedule-auto.ini (the paper's loop, only the PI configured) with S 10 %, J 3 %
// until kWearAt, then S 24 %, J 6 %; a probe every 300 s while compensating.
WearRun run_wear(std::uint64_t seed) {
  const config::Experiment e = config::load_experiment(
      std::string(STICTION_SOURCE_DIR) + "/config/experiments/schedule-auto.ini",
      {config::parse_override("valve.s=10"), config::parse_override("valve.j=3"),
       config::parse_override("commissioner.probe_interval=300"),
       config::parse_override("noise.seed=" + std::to_string(seed))});
  HealthParams hp;
  hp.s_maintenance = 14.0;
  hp.s_out_of_spec = 20.0;
  EXPECT_FALSE(hp.validate());
  AutoLoop loop(e.loop, e.commissioner, control::Mode::kAuto);
  sim::Plant plant(e.plant);
  ValveHealth health(hp);
  sim::ValveParams worn = e.plant.valve;
  worn.s = 24.0;
  worn.j = 6.0;

  WearRun r;
  const double ts = e.loop.ts;
  const auto scans = static_cast<long>(std::llround(kEnd / ts));
  for (long k = 0; k < scans; ++k) {
    const double t = static_cast<double>(k) * ts;
    if (k == static_cast<long>(std::llround(kWearAt / ts))) {
      r.commissionings_before = loop.status().commissionings;
      r.before = loop.commissioner().proposal();
      plant.set_valve(worn);
    }
    const double pv = plant.measure();
    const double stem = plant.stem();
    const control::LoopOutput out = loop.step({50.0, pv, control::PvQuality::kGood, stem});
    if (loop.event() != diagnosis::CommissionerEvent::kNone)
      r.events.push_back(std::to_string(static_cast<int>(t)) + " " +
                         diagnosis::to_string(loop.event()));
    const control::IndexSnapshot total = loop.loop().total_indexes();
    const diagnosis::StictionEstimate* estimate =
        carries_estimate(loop.event()) ? &loop.status().estimate : nullptr;
    if (health.step({t, out.op, stem, pv, loop.mode(), out.state, loop.commissioner().state(),
                     false, &total, estimate}))
      r.changes.push_back({t, health.status().status, health.status().reason});
    plant.advance(out.op, ts);
  }
  r.after = loop.commissioner().proposal();
  r.health = health.status();
  return r;
}

std::string describe(const WearRun& r) {
  std::ostringstream s;  // not "literal" + std::string: a false GCC 12 -Wrestrict at -O3
  s << "NE107 changes:";
  for (const Change& c : r.changes)
    s << " " << static_cast<int>(c.t) << ":" << to_string(c.status) << "/" << to_string(c.reason);
  s << "\nevents:";
  for (const std::string& e : r.events) s << " [" << e << "]";
  return s.str();
}

TEST(ValveWear, StatusAndRecommissioningFollowAGrowingS) {
  for (std::uint64_t seed : {1u, 2u}) {
    const WearRun r = run_wear(seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + "\n" + describe(r));

    // The healthy valve: commissioned once, S within 15 % of 10, a = 0.9 S/2.
    EXPECT_EQ(r.commissionings_before, 1);
    ASSERT_TRUE(r.before.valid);
    EXPECT_NEAR(r.before.s, 10.0, 1.5);
    EXPECT_NEAR(r.before.knocker_a, 0.45 * r.before.s, 1e-9);

    // Worn: a probe re-commissioned it with S within 15 % of 24.
    EXPECT_GE(r.health.estimates, 2u);
    ASSERT_TRUE(r.after.valid);
    EXPECT_NEAR(r.after.s, 24.0, 3.6);
    EXPECT_NEAR(r.after.knocker_a, 0.45 * r.after.s, 1e-9);
    EXPECT_GT(r.after.knocker_a, r.before.knocker_a * 1.8);
    bool drift = false;
    for (const std::string& ev : r.events)
      drift = drift || ev.find(diagnosis::to_string(diagnosis::CommissionerEvent::kDrift)) !=
                           std::string::npos;
    EXPECT_TRUE(drift);

    // NE107: function check while the first commissioning tests the valve, good
    // once it compensates (S 10 < 14), function check again during the probe
    // after the wear, then out of specification (S about 24 >= 20) for stiction.
    ASSERT_GE(r.changes.size(), 3u);
    EXPECT_EQ(r.changes.front().status, Ne107::kFunctionCheck);
    EXPECT_EQ(r.changes.front().reason, HealthReason::kCommissioning);
    bool good_before = false, check_after = false;
    for (const Change& c : r.changes) {
      if (c.t < kWearAt && c.status == Ne107::kGood) good_before = true;
      if (c.t > kWearAt && c.status == Ne107::kFunctionCheck) check_after = true;
      if (c.t < kWearAt) {
        EXPECT_NE(c.status, Ne107::kOutOfSpec);
      }
    }
    EXPECT_TRUE(good_before);
    EXPECT_TRUE(check_after);
    // After the re-commissioning's handover the status is out of specification
    // (until the next probe's function check).
    bool out_of_spec = false;
    for (const Change& c : r.changes)
      if (c.t > kWearAt && c.status == Ne107::kOutOfSpec) {
        out_of_spec = true;
        EXPECT_EQ(c.reason, HealthReason::kStiction);
      }
    EXPECT_TRUE(out_of_spec);
    EXPECT_NEAR(r.health.latest.s, 24.0, 3.6);
    EXPECT_NEAR(r.health.first.s, 10.0, 1.5);
    EXPECT_GT(r.health.reversals, 0);
    EXPECT_GT(r.health.travel, 0.0);
    EXPECT_GT(r.health.pulses, 0);
  }
}

}  // namespace
}  // namespace stiction::commissioning
