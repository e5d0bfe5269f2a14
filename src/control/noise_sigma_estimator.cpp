#include "control/noise_sigma_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "common/numeric.hpp"

namespace stiction::control {

namespace {
// 1.4826 / sqrt(6): median |r| to sigma for Gaussian r = e(k) - 2 e(k-1) + e(k-2).
constexpr double kMadToSigma = 1.482602218505602 / 2.449489742783178;
}  // namespace

ParamIssue NoiseSigmaParams::validate(double ts) const noexcept {
  const std::int64_t n = whole_scans(window, ts);
  if (n < 0) return {"noise_window", "noise_window must be a whole multiple of the scan period"};
  if (n < 8 || n > kMaxWindow) return {"noise_window", "noise_window must span 8 to 1024 scans"};
  return {};
}

NoiseSigmaEstimator::NoiseSigmaEstimator(const NoiseSigmaParams& params, double ts) noexcept
    : ts_(ts), n_(static_cast<int>(whole_scans(params.window, ts))) {}

void NoiseSigmaEstimator::reset() noexcept {
  abs_r_.clear();
  seen_ = 0;
}

void NoiseSigmaEstimator::retune(const NoiseSigmaParams& params) noexcept {
  const int n = static_cast<int>(whole_scans(params.window, ts_));
  if (n == n_) return;
  n_ = n;
  reset();
}

void NoiseSigmaEstimator::push(double e) noexcept {
  if (!std::isfinite(e)) return;
  if (seen_ == 2) {
    const auto held = sorted_.begin() + count();
    if (count() == n_) {  // the oldest residual leaves the sorted copy
      const double leaver = abs_r_.newest(static_cast<std::size_t>(n_ - 1));
      const auto old = std::lower_bound(sorted_.begin(), held, leaver);
      std::copy(old + 1, held, old);
    }
    const double r = std::fabs(e - 2.0 * e1_ + e2_);
    abs_r_.push(r);
    const auto last = sorted_.begin() + (count() - 1);  // the held ones, less the leaver
    const auto at = std::upper_bound(sorted_.begin(), last, r);
    std::copy_backward(at, last, last + 1);
    *at = r;
  } else {
    ++seen_;
  }
  e2_ = e1_;
  e1_ = e;
}

double NoiseSigmaEstimator::sigma() const noexcept {
  const auto n = static_cast<std::size_t>(count());
  if (n == 0) return 0.0;
  double median = sorted_[n / 2];
  if (n % 2 == 0) median = 0.5 * (median + sorted_[n / 2 - 1]);
  return kMadToSigma * median;
}

}  // namespace stiction::control
