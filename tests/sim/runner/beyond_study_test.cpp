// Beyond the paper's study: the banded supervisor and the simulation-only
// baselines (two-move, IOL) on the Table 3 grid and in the set-point run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "config/experiment.hpp"
#include "sim/runner/scenario.hpp"
#include "sim/runner/table3.hpp"

namespace stiction::runner {
namespace {

std::string experiment(const char* name) {
  return std::string(STICTION_SOURCE_DIR) + "/config/experiments/" + name + ".ini";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(BeyondStudy, ShippedExperimentsLoad) {
  for (const char* name : {"schedule-banded-knocker", "schedule-banded-cr", "schedule-two-move",
                           "schedule-iol", "table3-beyond"})
    EXPECT_NO_THROW((void)config::load_experiment(experiment(name))) << name;
}

TEST(BeyondStudy, SchedulesNameTheBaselines) {
  const config::Experiment e = config::load_experiment(experiment("schedule-two-move"));
  ASSERT_EQ(e.spec.modes.size(), 4u);
  EXPECT_EQ(e.spec.modes[3].baseline, config::Baseline::kTwoMove);
  EXPECT_EQ(e.spec.modes[3].mode, control::Mode::kManual);  // the loop tracks the moves
  const config::Experiment s = config::load_experiment(experiment("setpoint"));
  std::vector<std::string> labels;
  for (const Scenario& sc : scenarios_of(s)) labels.push_back(sc.label);
  EXPECT_NE(std::find(labels.begin(), labels.end(), "setpoint_iol"), labels.end());
  EXPECT_NE(std::find(labels.begin(), labels.end(), "setpoint_banded+knocker"), labels.end());
  // An unknown name lists the baselines among the choices.
  try {
    (void)config::load_experiment(experiment("schedule-iol"),
                                  {config::parse_override("experiment.modes=0:iol2")});
    FAIL() << "iol2 accepted";
  } catch (const config::ConfigException& ex) {
    EXPECT_NE(std::string(ex.what()).find("banded+cr, auto, two-move, iol"), std::string::npos)
        << ex.what();
  }
}

// Fig. 13: the paper's supervisor holds the PV 0.7 % off the new set point
// after the step to 55 %; every HOLD of the banded one, short or long, keeps
// its mean |e| within 0.3 % (the largest is 0.296 %, on x86-64, arm64 and
// armhf alike), and every long one its mean error within 0.35 %.
TEST(BeyondStudy, BandedHoldsDoNotParkOffSetPoint) {
  const config::Experiment e = config::load_experiment(experiment("setpoint"));
  for (const Scenario& sc : scenarios_of(e)) {
    if (sc.label != "setpoint_banded+knocker" && sc.label != "setpoint_proposed+knocker") continue;
    const RunResult r = run_scenario(sc);
    double worst = 0;
    for (const HoldSegment& h : r.holds) {
      const bool banded = sc.label == "setpoint_banded+knocker";
      if (banded) {
        EXPECT_LE(h.mean_abs_e, 0.3) << "HOLD from " << h.start << " s";
      }
      if (h.end - h.start < 5.0) continue;
      worst = std::max(worst, std::fabs(h.mean_e));
      if (banded) {
        EXPECT_LE(std::fabs(h.mean_e), 0.35) << "HOLD from " << h.start << " s";
      }
    }
    RecordProperty(sc.label + "_worst_long_hold_offset", std::to_string(worst));
    if (sc.label == "setpoint_proposed+knocker") {
      EXPECT_GT(worst, 0.5);  // the weakness the banded mode addresses
    }
  }
}

// Other noise seeds: before the entry tested the quarter means of e, a HOLD
// could start on a PV still settling from a slip that ef had not yet shown,
// and end within TP at 0.3-0.9 % mean |e|. Seed 1 (above) is not the only
// one that must behave: over noise seeds 1-10 of the set-point run (46
// holds, 4 of them over 0.3 % mean |e|, on x86-64 and arm64; 32 of 77
// before; the paper's supervisor 19) at most 8 may.
TEST(BeyondStudy, FewBandedHoldsOfAnyLengthParkOffSetPoint) {
  int holds = 0, parked = 0, parked_paper = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const config::Experiment e = config::load_experiment(
        experiment("setpoint"),
        {config::parse_override("noise.seed=" + std::to_string(seed)),
         config::parse_override("experiment.variants=banded+knocker, proposed+knocker")});
    for (const Scenario& sc : scenarios_of(e)) {
      const RunResult r = run_scenario(sc);
      const bool banded = sc.label == "setpoint_banded+knocker";
      for (const HoldSegment& h : r.holds) {
        holds += banded;
        (banded ? parked : parked_paper) += h.mean_abs_e > 0.3;
      }
    }
  }
  RecordProperty("banded_holds", std::to_string(holds));
  RecordProperty("banded_holds_over_0.3", std::to_string(parked));
  RecordProperty("paper_holds_over_0.3", std::to_string(parked_paper));
  EXPECT_GE(holds, 20);  // it does hold
  EXPECT_LE(parked, 8);
  EXPECT_GT(parked_paper, 2 * parked);
}

using Cells = std::map<std::pair<double, std::string>, Table3Row>;

// A reduced grid (J = 3, 4.5, 6; 8 realizations) of the cheap schemes, and
// the IOL (slower: the positioner runs at the plant step) on 3 realizations.
class BeyondTable3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::vector<config::Override> grid{config::parse_override("sweep.j=3, 4.5, 6")};
    auto with = [&](std::vector<config::Override> o) {
      o.insert(o.end(), grid.begin(), grid.end());
      return o;
    };
    const Table3Result main = run_table3(config::load_experiment(
        experiment("table3-beyond"),
        with({config::parse_override(
                  "sweep.bases=schedule-knocker.ini, schedule-banded-knocker.ini, "
                  "schedule-two-move.ini"),
              config::parse_override("sweep.realizations=8")})));
    const Table3Result iol = run_table3(config::load_experiment(
        experiment("table3-beyond"), with({config::parse_override("sweep.bases=schedule-iol.ini"),
                                           config::parse_override("sweep.realizations=3")})));
    cells_ = new Cells;
    rows_ = 0;
    for (const Table3Result* t : {&main, &iol})
      for (const Table3Row& r : t->rows) {
        (*cells_)[{r.j, r.scheme}] = r;
        ++rows_;
      }
    scenarios_ = main.scenarios + iol.scenarios;
  }
  static void TearDownTestSuite() { delete cells_; }
  static const Table3Row& at(double j, const char* scheme) { return cells_->at({j, scheme}); }
  static Cells* cells_;
  static std::size_t rows_, scenarios_;
  static constexpr double kJ[] = {3.0, 4.5, 6.0};
};
Cells* BeyondTable3::cells_ = nullptr;
std::size_t BeyondTable3::rows_ = 0, BeyondTable3::scenarios_ = 0;

TEST_F(BeyondTable3, HasEveryCell) {
  EXPECT_EQ(scenarios_, 3u * 3 * 8 + 3u * 3);
  // pi, pi_knocker, proposed_knocker, banded_knocker, two-move | pi, pi_knocker, iol
  EXPECT_EQ(rows_, 3u * 5 + 3u * 3);
  for (double j : kJ) {
    EXPECT_EQ(at(j, "banded_knocker").n, 8);
    EXPECT_EQ(at(j, "two-move").n, 8);
    EXPECT_EQ(at(j, "iol").n, 3);
  }
}

TEST_F(BeyondTable3, BandedCutsIaeBelowTheKnockerWithAFractionOfItsReversals) {
  std::vector<double> iae, vr;
  for (double j : kJ) {
    const Table3Row& k = at(j, "pi_knocker");
    const Table3Row& b = at(j, "banded_knocker");
    iae.push_back(b.iae_mean / k.iae_mean);
    vr.push_back(b.vr_mean / k.vr_mean);
    EXPECT_LT(b.iae_mean, k.iae_mean) << "J " << j;
    EXPECT_LT(b.vr_mean, k.vr_mean) << "J " << j;
    RecordProperty("J" + std::to_string(j) + "_banded_iae_ratio", std::to_string(iae.back()));
    RecordProperty("J" + std::to_string(j) + "_banded_vr_ratio", std::to_string(vr.back()));
  }
  // On the full grid (10 realizations) the event-integrated plant gives IAE
  // 0.55-0.68 and VR 0.21-0.33 of PI + Knocker's per J, medians 0.62 and 0.23;
  // this reduced grid (8 realizations) gives IAE 0.54-0.61 and VR 0.14-0.24.
  EXPECT_LT(median(iae), 0.85);
  EXPECT_LT(median(vr), 0.6);
}

TEST_F(BeyondTable3, TwoMoveLandsOnSetPointInTwoMoves) {
  for (double j : kJ) {
    const Table3Row& t = at(j, "two-move");
    EXPECT_LE(t.vr_mean, 2.0) << "J " << j;  // two moves: at most two reversals
    EXPECT_LT(t.iae_mean, 0.85 * at(j, "pi_knocker").iae_mean) << "J " << j;
    EXPECT_LT(t.iae_std, 0.05) << "J " << j;  // the oracle leaves only the noise to chance
  }
}

TEST_F(BeyondTable3, IolReachesTheNoiseFloorAtTheCostOfReversals) {
  for (double j : kJ) {
    const Table3Row& i = at(j, "iol");
    // Mean |e| of the 0.2 % noise alone is 0.16 %; the positioner passes the
    // noise the PI acts on to the stem, so it reverses every few scans.
    EXPECT_LT(i.iae_mean, 0.2) << "J " << j;
    // PI + Knocker's mean over these 3 realizations scatters: 0.30 % at J = 3
    // on arm64 (FMA contraction changes every trajectory), where IOL's 0.179
    // was 0.604 of it. The full grid gives 0.41-0.49.
    EXPECT_LT(i.iae_mean, 0.7 * at(j, "pi_knocker").iae_mean) << "J " << j;
    EXPECT_GT(i.vr_mean, 2.0 * at(j, "pi_knocker").vr_mean) << "J " << j;
  }
}

}  // namespace
}  // namespace stiction::runner
