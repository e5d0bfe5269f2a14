#include "hal/analog/ne43.hpp"

#include <cmath>

namespace stiction::hal::analog {

Ne43Band classify_ne43(double ma) noexcept {
  constexpr double tol = kNe43EdgeTolerance;
  if (!std::isfinite(ma)) return Ne43Band::kNotANumber;
  if (ma <= kNe43FailureLow + tol) return Ne43Band::kFailureLow;
  if (ma < kNe43RangeLow - tol) return Ne43Band::kBelowRange;
  if (ma < kLoopZero - tol) return Ne43Band::kSaturatedLow;
  if (ma <= kLoopFull + tol) return Ne43Band::kMeasurement;
  if (ma <= kNe43RangeHigh + tol) return Ne43Band::kSaturatedHigh;
  if (ma < kNe43FailureHigh - tol) return Ne43Band::kAboveRange;
  return Ne43Band::kFailureHigh;
}

std::string_view to_string(Ne43Band b) noexcept {
  switch (b) {
    case Ne43Band::kFailureLow:
      return "failure-low";
    case Ne43Band::kBelowRange:
      return "below-range";
    case Ne43Band::kSaturatedLow:
      return "saturated-low";
    case Ne43Band::kMeasurement:
      return "measurement";
    case Ne43Band::kSaturatedHigh:
      return "saturated-high";
    case Ne43Band::kAboveRange:
      return "above-range";
    case Ne43Band::kFailureHigh:
      return "failure-high";
    case Ne43Band::kNotANumber:
      return "not-a-number";
  }
  return "?";
}

Ne43Confirmation::Ne43Confirmation(double confirm_s, double ts) noexcept
    : confirm_ns_(std::llround(confirm_s * 1e9)),
      confirm_scans_(confirm_s > 0 && ts > 0
                         ? static_cast<std::int64_t>(std::ceil(confirm_s / ts - 1e-9))
                         : 0) {}

Ne43Verdict Ne43Confirmation::step(bool failure, std::int64_t now_ns) noexcept {
  if (!failure) {
    failing_scans_ = 0;
    return Ne43Verdict::kValid;
  }
  if (failing_scans_ == 0) onset_ns_ = now_ns;
  ++failing_scans_;
  const std::int64_t since_onset = failing_scans_ - 1;
  if (since_onset >= confirm_scans_ || now_ns - onset_ns_ >= confirm_ns_)
    return Ne43Verdict::kFault;
  return Ne43Verdict::kConfirming;
}

}  // namespace stiction::hal::analog
