// On-line robust estimate of the PV noise standard deviation (MAD of the second difference).
#pragma once

#include <algorithm>
#include <array>

#include "common/fixed_ring.hpp"
#include "common/param_issue.hpp"

namespace stiction::control {

struct NoiseSigmaParams {
  /// Largest window the estimator can hold, in scans (memory is fixed at build).
  static constexpr int kMaxWindow = 1024;

  double window = 10.0;  ///< span of residuals the median is taken over, s; 8..kMaxWindow scans

  [[nodiscard]] ParamIssue validate(double ts) const noexcept;
};

/// The measurement noise of e = SP - PV, estimated from its high-frequency part.
/// Each scan the second difference
///
///     r(k) = e(k) - 2 e(k-1) + e(k-2)
///
/// removes the process's slow motion (a ramp exactly; a first-order response up
/// to its curvature, Ts^2 e''), so for white noise of standard deviation sigma,
/// r has standard deviation sqrt(6) sigma (1 + 4 + 1). Over the last N = window/Ts
/// residuals,
///
///     sigma = 1.4826 median(|r|) / sqrt(6)
///
/// (1.4826 makes the median absolute value a consistent sigma estimate for a
/// Gaussian, and r has median 0 by symmetry). The median ignores up to half the
/// window being outliers, so set-point steps and valve slips (a few large r each)
/// do not inflate it the way a standard deviation would.
///
/// Preconditions of the estimate: the noise is white (coloured noise lowers r
/// relative to sigma), and the sampling is fast enough that Ts^2 |e''| is well
/// below sigma between slips. The window is also kept sorted (binary search and a
/// move of the elements past it, O(N) memory traffic but about 40 ns at N = 200,
/// where an nth_element per scan took about 1.2 us), so push() is O(N) worst
/// case and sigma() O(1); neither allocates nor throws. Non-finite e is ignored.
class NoiseSigmaEstimator {
 public:
  /// Precondition: !params.validate(ts).
  NoiseSigmaEstimator(const NoiseSigmaParams& params, double ts) noexcept;

  /// Forget everything (no residuals, ready() false).
  void reset() noexcept;

  void push(double e) noexcept;

  /// True once the window holds N residuals.
  [[nodiscard]] bool ready() const noexcept { return count() >= n_; }
  /// Residuals held, 0..N.
  [[nodiscard]] int count() const noexcept { return std::min(static_cast<int>(abs_r_.size()), n_); }
  /// The estimate over the residuals held, %; 0 with none.
  [[nodiscard]] double sigma() const noexcept;

  /// Change the window; the history restarts if its length in scans changes.
  void retune(const NoiseSigmaParams& params) noexcept;

 private:
  double ts_;
  int n_;                       // window in residuals
  int seen_ = 0;                // samples since reset, saturating at 2 (for the difference)
  double e1_ = 0.0, e2_ = 0.0;  // e(k-1), e(k-2)
  FixedRing<double, NoiseSigmaParams::kMaxWindow> abs_r_;  // |r|; the newest count() are the window
  std::array<double, NoiseSigmaParams::kMaxWindow> sorted_{};  // those count() values, ascending
};

}  // namespace stiction::control
