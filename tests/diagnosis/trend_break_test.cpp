#include "diagnosis/trend_break.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace stiction::diagnosis {
namespace {

// Residual sum of squares of y on the columns of x, by QR: the reference the
// O(n) suffix-sum solution must reproduce.
double rss(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::VectorXd theta = x.colPivHouseholderQr().solve(y);
  return (y - x * theta).squaredNorm();
}

// Brute force: for every c, the location model by QR; then the quartic F at the best c.
TrendBreak brute_force(const std::vector<double>& v, double direction, int min_side) {
  const int n = static_cast<int>(v.size());
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t(i) = 2.0 * i / (n - 1) - 1.0;
  TrendBreak best;
  double best_rss = std::numeric_limits<double>::infinity();
  for (int c = min_side; c <= n - 1 - min_side; ++c) {
    Eigen::MatrixXd x(n, 5);
    for (int i = 0; i < n; ++i) {
      const double u = std::max(0.0, t(i) - t(c));
      x.row(i) << 1.0, t(i), t(i) * t(i), u, u * u;
    }
    const Eigen::VectorXd theta = x.colPivHouseholderQr().solve(y);
    if (!(theta(3) * direction > 0)) continue;
    const double r = (y - x * theta).squaredNorm();
    if (r < best_rss) {
      best_rss = r;
      best.index = c;
    }
  }
  if (best.index < 0) return best;
  Eigen::MatrixXd q(n, 6);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < 5; ++p) q(i, p) = std::pow(t(i), p);
    q(i, 5) = std::max(0.0, t(i) - t(best.index));
  }
  const Eigen::VectorXd theta = q.colPivHouseholderQr().solve(y);
  const double r0 = rss(q.leftCols(5), y), r1 = rss(q, y);
  best.f = theta(5) * direction > 0 ? (r0 - r1) / (r1 / (n - 6)) : 0.0;
  return best;
}

TEST(TrendBreak, MatchesBruteForceLeastSquares) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 40 + 7 * trial;
    const int kink = n / 3 + trial % 5;
    std::vector<double> y(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      y[static_cast<std::size_t>(i)] =
          50.0 + 0.01 * i + (i > kink ? 0.08 * (i - kink) : 0.0) + noise(rng);
    const TrendBreak fast = find_trend_break(y, +1.0, 3);
    const TrendBreak ref = brute_force(y, +1.0, 3);
    SCOPED_TRACE(trial);
    ASSERT_EQ(fast.index, ref.index);
    EXPECT_NEAR(fast.f, ref.f, 1e-6 * ref.f);
  }
}

TEST(TrendBreak, FindsANoiseFreeKinkExactly) {
  std::vector<double> y(100);
  for (int i = 0; i < 100; ++i)
    y[static_cast<std::size_t>(i)] = i < 60 ? 10.0 : 10.0 + 0.5 * (i - 60);
  const TrendBreak b = find_trend_break(y, +1.0);
  EXPECT_EQ(b.index, 60);
  EXPECT_NEAR(b.slope_change, 0.5, 1e-9);
  EXPECT_NEAR(b.level, 10.0, 1e-9);
  EXPECT_GT(b.f, 1e6);  // no quartic follows a kink
}

TEST(TrendBreak, TheSlopeMustJumpTheRequiredWay) {
  std::vector<double> y(100);
  for (int i = 0; i < 100; ++i) y[static_cast<std::size_t>(i)] = i < 60 ? 0.0 : -0.5 * (i - 60);
  const TrendBreak right = find_trend_break(y, -1.0);
  EXPECT_EQ(right.index, 60);
  const TrendBreak wrong = find_trend_break(y, +1.0);
  EXPECT_NE(wrong.index, 60);
  EXPECT_LT(wrong.f, 1e-3 * right.f);  // only a weak, upward bend of the quartic's misfit
}

// A sinusoid over a half period is a smooth trend: F stays of the order of noise
// for amplitudes up to 50 times the noise (0.2 % on a 10 % sine; beyond, the
// quartic's own misfit shows: about 20 at 200 times).
TEST(TrendBreak, LargeSmoothOscillationIsNoBreak) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (const double amplitude : {1.0, 3.0, 10.0}) {
    for (const double start : {0.0, 0.3, 0.6}) {
      std::vector<double> y(200);
      for (int i = 0; i < 200; ++i)
        y[static_cast<std::size_t>(i)] =
            50.0 + amplitude * std::sin(std::numbers::pi * (start + i / 200.0)) + noise(rng);
      SCOPED_TRACE(testing::Message() << "amplitude " << amplitude << " start " << start);
      EXPECT_LT(find_trend_break(y, +1.0).f, 10.0);
      EXPECT_LT(find_trend_break(y, -1.0).f, 10.0);
    }
  }
}

TEST(TrendBreak, ShortOrOversizedRecordsAreNotSearched) {
  const std::vector<double> short_one(12, 1.0);
  EXPECT_EQ(find_trend_break(short_one, 1.0).index, -1);
  const std::vector<double> long_one(kMaxTrendBreakPoints + 1, 1.0);
  EXPECT_EQ(find_trend_break(long_one, 1.0).index, -1);
  EXPECT_EQ(find_trend_break(long_one, 1.0).f, 0.0);
}

}  // namespace
}  // namespace stiction::diagnosis
