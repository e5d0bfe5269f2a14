#include "control/pi_controller.hpp"

#include <algorithm>
#include <cmath>

#include "control/numeric.hpp"

namespace stiction::control {

ParamIssue PiParams::validate(double ts) const noexcept {
  if (!(ts > 0.0) || !std::isfinite(ts)) return {"ts", "scan period must be finite and > 0"};
  if (!(kc > 0.0 && kc <= 1000.0)) return {"kc", "kc must be in (0, 1000]"};
  if (!(ti > 0.0 && ti <= 1e5)) return {"ti", "ti must be in (0, 1e5] s"};
  if (!(out_min >= -100.0 && out_max <= 200.0 && out_min < out_max))
    return {"out_max", "need -100 <= out_min < out_max <= 200"};
  return {};
}

PiController::PiController(const PiParams& params, double ts) noexcept : p_(params), ts_(ts) {}

double PiController::step(double e) noexcept {
  if (!std::isfinite(e)) return u_;
  double i = i_ + p_.kc * ts_ / p_.ti * e;
  // Integrate only up to the value that puts the output on the limit the error
  // pushes towards; never pull the integrator back because P alone saturates.
  if (e > 0.0) i = std::min(i, std::max(i_, p_.out_max - p_.kc * e));
  if (e < 0.0) i = std::max(i, std::min(i_, p_.out_min - p_.kc * e));
  i_ = i;
  e_last_ = e;
  u_ = clamp(p_.kc * e + i_, p_.out_min, p_.out_max);
  return u_;
}

double PiController::track(double u, double e) noexcept {
  if (!std::isfinite(u)) return u_;
  if (std::isfinite(e)) e_last_ = e;
  u_ = clamp(u, p_.out_min, p_.out_max);
  i_ = u_ - p_.kc * e_last_;
  return u_;
}

void PiController::retune(const PiParams& params) noexcept {
  p_ = params;
  u_ = clamp(u_, p_.out_min, p_.out_max);
  i_ = u_ - p_.kc * e_last_;
}

void PiController::reset(double u) noexcept {
  u_ = std::isfinite(u) ? clamp(u, p_.out_min, p_.out_max) : p_.out_min;
  i_ = u_;
  e_last_ = 0.0;
}

}  // namespace stiction::control
