// The paper's simulation study, reproduced: checked against the paper's Table 3
// and against the acceptance figures of the study.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "common/numeric.hpp"
#include "config/experiment.hpp"
#include "sim/runner/report.hpp"
#include "sim/runner/scenario.hpp"
#include "sim/runner/table3.hpp"

namespace stiction::runner {
namespace {

std::string experiment(const char* name) {
  return std::string(STICTION_SOURCE_DIR) + "/config/experiments/" + name + ".ini";
}

TEST(PaperStudy, ValveSignatureGivesTheConfiguredSAndJ) {
  struct Case {
    double s, j;
  };
  for (const Case c : {Case{16, 4}, Case{10, 2}, Case{20, 8}, Case{13.2, 1.2}}) {
    const config::Experiment e = config::load_experiment(
        experiment("signature"), {config::parse_override("valve.s=" + config::format_real(c.s)),
                                  config::parse_override("valve.j=" + config::format_real(c.j))});
    const sim::SignatureResult r = sim::measure_signature(e.signature);
    EXPECT_NEAR(r.s, c.s, 0.5) << "S " << c.s << " J " << c.j;
    EXPECT_NEAR(r.j, c.j, 0.5) << "S " << c.s << " J " << c.j;
    EXPECT_GE(r.reversals, 3);
    std::ostringstream name, value;  // not "S" + std::string: a false GCC 12 -Wrestrict at -O3
    name << "S" << std::to_string(c.s) << "_J" << std::to_string(c.j);
    value << std::to_string(r.s) << "/" << std::to_string(r.j);
    RecordProperty(name.str(), value.str());
  }
}

TEST(PaperStudy, NoiseFreeLimitCycleConvergesWithThePlantStep) {
  // PI alone, noise off: IAE over [150, 400) s and the limit-cycle period must
  // change by less than 1 % when the plant step (and the valve's RK4 substep) halves.
  auto run = [](double step, double substep) {
    config::Experiment e = config::load_experiment(
        experiment("schedule-knocker"),
        {config::parse_override("experiment.modes=0:pi"),
         config::parse_override("experiment.windows=lc:150:400"),
         config::parse_override("noise.sigma=0"),
         config::parse_override("plant.step=" + config::format_real(step)),
         config::parse_override("valve.substep=" + config::format_real(substep))});
    const RunResult r = run_scenario(scenarios_of(e).at(0));
    return std::pair{r.windows.at(0).indexes.iae, 1.0 / r.f_osc_measured};
  };
  const auto [iae1, period1] = run(1e-3, 5e-7);
  const auto [iae2, period2] = run(5e-4, 5e-7);
  const auto [iae3, period3] = run(1e-3, 2.5e-7);
  EXPECT_GT(iae1, 1.0);  // a real limit cycle
  EXPECT_LT(std::fabs(iae2 / iae1 - 1), 0.01) << iae1 << " vs " << iae2;
  EXPECT_LT(std::fabs(period2 / period1 - 1), 0.01) << period1 << " vs " << period2;
  EXPECT_LT(std::fabs(iae3 / iae1 - 1), 0.01) << iae1 << " vs " << iae3;
  EXPECT_LT(std::fabs(period3 / period1 - 1), 0.01) << period1 << " vs " << period3;
  RecordProperty("iae_step_1e-3", std::to_string(iae1));
  RecordProperty("iae_step_5e-4", std::to_string(iae2));
  RecordProperty("period_step_1e-3", std::to_string(period1));
  RecordProperty("period_step_5e-4", std::to_string(period2));
}

TEST(PaperStudy, SameSeedRepeatsExactly) {
  const config::Experiment e = config::load_experiment(experiment("schedule-knocker"));
  std::vector<TraceRow> a, b;
  (void)run_scenario(scenarios_of(e).at(0), &a);
  (void)run_scenario(scenarios_of(e).at(0), &b);
  ASSERT_EQ(a.size(), 8000u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].pv, b[i].pv) << i;
    ASSERT_EQ(a[i].op, b[i].op) << i;
  }
}

using Cells = std::map<std::pair<double, std::string>, Table3Row>;

const Table3Row& at(const Cells& c, double j, const char* scheme) {
  return c.at({j, scheme});
}

Cells cells_of(const Table3Result& t) {
  Cells c;
  for (const Table3Row& r : t.rows) c[{r.j, r.scheme}] = r;
  return c;
}

class Table3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const config::Experiment e = config::load_experiment(experiment("table3"));
    result_ = new Table3Result(run_table3(e));
    paper_ = new std::vector<PaperRow>(read_paper_table3(
        std::string(STICTION_SOURCE_DIR) + "/config/reference/cuadros2012_table3.csv"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete paper_;
  }
  static double paper_iae(double j, const std::string& scheme) {
    for (const PaperRow& p : *paper_)
      if (std::fabs(p.j - j) < 1e-9 && p.scheme == scheme) return p.iae;
    return kNaN;
  }
  static Table3Result* result_;
  static std::vector<PaperRow>* paper_;
};
Table3Result* Table3::result_ = nullptr;
std::vector<PaperRow>* Table3::paper_ = nullptr;

TEST_F(Table3, HasEveryCell) {
  EXPECT_EQ(result_->scenarios, 140u);
  EXPECT_EQ(result_->rows.size(), 35u);
  for (const Table3Row& r : result_->rows) EXPECT_EQ(r.n, 10);
}

TEST_F(Table3, PiOnlyIaeWithinTwentyFivePercentOfThePaper) {
  for (const Table3Row& r : result_->rows) {
    if (r.scheme != "pi") continue;
    const double paper = paper_iae(r.j, "pi");
    EXPECT_LT(std::fabs(r.iae_mean / paper - 1), 0.25)
        << "J " << r.j << ": " << r.iae_mean << " vs paper " << paper;
  }
}

TEST_F(Table3, PulseCompensatorsCutIaeAtLeastTwoAndAHalfTimes) {
  const Cells c = cells_of(*result_);
  for (double j : {3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0}) {
    const double pi = at(c, j, "pi").iae_mean;
    EXPECT_GE(pi / at(c, j, "pi_knocker").iae_mean, 2.5) << "J " << j;
    EXPECT_GE(pi / at(c, j, "pi_cr").iae_mean, 2.5) << "J " << j;
  }
}

// The paper's comparisons are between means of 10 noise realizations whose
// compensated runs scatter widely (stick-slip decisions), so a claim "A <= B at
// every J" read literally holds for some seeds and not others. The checks are
// statistical: at no J is the claim violated by more than 2.5 standard errors
// of the difference, and pooled over the grid it holds outright.
double se(const Table3Row& r, double Table3Row::*std) {
  return r.*std / std::sqrt(r.n);
}

TEST_F(Table3, ProposedKeepsKnockerIaeWithHalfItsReversals) {
  const Cells c = cells_of(*result_);
  double proposed = 0, knocker = 0;
  for (double j : {3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0}) {
    const Table3Row& k = at(c, j, "pi_knocker");
    const Table3Row& p = at(c, j, "proposed_knocker");
    const double z = (p.iae_mean - 1.1 * k.iae_mean) /
                     std::hypot(se(p, &Table3Row::iae_std), 1.1 * se(k, &Table3Row::iae_std));
    EXPECT_LT(z, 2.5) << "J " << j << ": proposed IAE " << p.iae_mean << " vs 1.1 x " << k.iae_mean;
    EXPECT_LE(p.vr_mean, 0.5 * k.vr_mean) << "J " << j;
    proposed += p.iae_mean;
    knocker += k.iae_mean;
  }
  EXPECT_LE(proposed / knocker, 1.0) << "pooled over J";
  RecordProperty("pooled_iae_ratio", std::to_string(proposed / knocker));
}

TEST_F(Table3, CrReversesAtLeastAsOftenAsTheKnockerAndProposedCrFarLess) {
  // At gamma = S/2 CR's swing equals the reversal threshold (README, "Where and
  // why we differ" 1): CR and the Knocker reverse about equally often, CR not
  // significantly less at any J and more pooled over the grid.
  const Cells c = cells_of(*result_);
  double diff = 0, var = 0;
  for (double j : {3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0}) {
    const Table3Row& cr = at(c, j, "pi_cr");
    const Table3Row& kn = at(c, j, "pi_knocker");
    const double se_d = std::hypot(se(cr, &Table3Row::vr_std), se(kn, &Table3Row::vr_std));
    EXPECT_GT((cr.vr_mean - kn.vr_mean) / se_d, -2.5) << "J " << j;
    EXPECT_LE(at(c, j, "proposed_cr").vr_mean, 0.6 * cr.vr_mean) << "J " << j;
    diff += cr.vr_mean - kn.vr_mean;
    var += se_d * se_d;
  }
  EXPECT_GT(diff, 0.0) << "pooled over J; z = " << diff / std::sqrt(var);
}

TEST(Table3Knife, CrWithGammaAboveHalfSReversesFarMoreThanTheKnocker) {
  // Just above the knife edge (gamma = 0.5625 S, cr.gamma = 9 for S = 16) the
  // swing alone reverses a stuck stem, and CR's VR is of the paper's magnitude.
  const config::Experiment e = config::load_experiment(
      experiment("table3"), {config::parse_override("sweep.gamma_per_s=0.5625"),
                             config::parse_override("sweep.j=3, 4.5, 6")});
  const Cells c = cells_of(run_table3(e));
  double cr = 0, kn = 0;
  for (double j : {3.0, 4.5, 6.0}) {
    EXPECT_GT(at(c, j, "pi_cr").vr_mean, 2.0 * at(c, j, "pi_knocker").vr_mean) << "J " << j;
    cr += at(c, j, "pi_cr").vr_mean;
    kn += at(c, j, "pi_knocker").vr_mean;
  }
  EXPECT_GT(cr, 3.0 * kn) << "pooled over J (the paper: about 4 times)";
}

TEST_F(Table3, ConvergesInDistributionWhenThePlantStepHalves) {
  // Stick-slip decisions decorrelate single compensated runs between step sizes,
  // so the two tables are nearly independent samples of the same distribution:
  // the difference of two means then has the standard error
  // sqrt(SE_a^2 + SE_b^2), and without bias z = diff / that is ~N(0, 1).
  const config::Experiment e =
      config::load_experiment(experiment("table3"), {config::parse_override("plant.step=0.0005")});
  const Table3Result halved = run_table3(e);
  Cells a = cells_of(*result_), b = cells_of(halved);
  int n = 0, within1 = 0;
  double sum_z = 0, max_z = 0;
  for (const auto& [key, ra] : a) {
    const Table3Row& rb = b.at(key);
    for (int metric = 0; metric < 2; ++metric) {
      const double ma = metric ? ra.vr_mean : ra.iae_mean, mb = metric ? rb.vr_mean : rb.iae_mean;
      const double sa = (metric ? ra.vr_std : ra.iae_std) / std::sqrt(ra.n);
      const double sb = (metric ? rb.vr_std : rb.iae_std) / std::sqrt(rb.n);
      if (sa + sb == 0) continue;
      const double z = (mb - ma) / std::hypot(sa, sb);
      ++n;
      within1 += std::fabs(z) < 1;
      sum_z += z;
      max_z = std::fmax(max_z, std::fabs(z));
    }
  }
  RecordProperty("cells", n);
  RecordProperty("within_1_sigma", within1);
  RecordProperty("max_abs_z", std::to_string(max_z));
  EXPECT_GT(n, 60);
  EXPECT_LT(max_z, 3.5);                           // no cell beyond chance
  EXPECT_GE(within1, static_cast<int>(0.55 * n));  // ~68 % expected
  EXPECT_LT(std::fabs(sum_z / n), 0.4);            // no systematic shift
}

}  // namespace
}  // namespace stiction::runner
