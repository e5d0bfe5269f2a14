#include "control/butterworth_lowpass.hpp"

#include <cmath>
#include <numbers>

namespace stiction::control {

ParamIssue ButterworthParams::validate(double ts) const noexcept {
  if (!(ts > 0.0) || !std::isfinite(ts)) return {"ts", "scan period must be finite and > 0"};
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.45 / ts))
    return {"cutoff_hz", "cutoff must be in (0, 0.45/Ts) Hz (below the Nyquist frequency)"};
  return {};
}

ButterworthLowpass::ButterworthLowpass(const ButterworthParams& params, double ts) noexcept {
  redesign(params, ts);
  reset(0.0);
}

void ButterworthLowpass::redesign(const ButterworthParams& params, double ts) noexcept {
  const double k = std::tan(std::numbers::pi * params.cutoff_hz * ts);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  b0_ = k2 * norm;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (k2 - 1.0) * norm;
  a2_ = (1.0 - std::numbers::sqrt2 * k + k2) * norm;
  reset(y_);
}

void ButterworthLowpass::reset(double value) noexcept {
  if (!std::isfinite(value)) value = 0.0;
  // Steady state of the transposed DF-II for constant input = output = value.
  y_ = value;
  s2_ = (b2_ - a2_) * value;
  s1_ = (b1_ - a1_) * value + s2_;
}

double ButterworthLowpass::step(double x) noexcept {
  if (!std::isfinite(x)) return y_;
  y_ = b0_ * x + s1_;
  s1_ = b1_ * x - a1_ * y_ + s2_;
  s2_ = b2_ * x - a2_ * y_;
  return y_;
}

}  // namespace stiction::control
