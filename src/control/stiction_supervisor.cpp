#include "control/stiction_supervisor.hpp"

#include <algorithm>
#include <cmath>

#include "common/numeric.hpp"

namespace stiction::control {

ParamIssue SupervisorParams::validate(double ts) const noexcept {
  const std::int64_t np = whole_scans(tp, ts);
  if (np < 0) return {"tp", "tp must be a whole multiple of the scan period"};
  if (np < 2 || np > kMaxWindow) return {"tp", "tp must span 2 to 4096 scans"};
  if (!kDelta1Range.contains(delta1)) return out_of_range("delta1", kDelta1Range);
  if (!kMarginRange.contains(delta2_margin)) return out_of_range("delta2_margin", kMarginRange);
  if (!kDelta2MinRange.contains(delta2_min)) return out_of_range("delta2_min", kDelta2MinRange);
  if (!kRearmRange.contains(n_r)) return out_of_range("n_r", kRearmRange);
  if (const ParamIssue f = ButterworthParams{filter_hz}.validate(ts)) return {"filter_hz", f.what};
  return {};
}

StictionSupervisor::StictionSupervisor(const SupervisorParams& params, double ts) noexcept
    : p_(params),
      ts_(ts),
      np_(static_cast<int>(whole_scans(params.tp, ts))),
      filter_(ButterworthParams{params.filter_hz}, ts) {}

void StictionSupervisor::reset(double e) noexcept {
  if (!std::isfinite(e)) e = 0.0;
  filter_.reset(e);
  ef_last_ = e;
  d_ = 0.0;
  state_ = SupervisorState::kCompensating;
  calm_ = 0;
  high_ = 0;
  abs_e_.clear();
}

void StictionSupervisor::retune(const SupervisorParams& params) noexcept {
  const int np = static_cast<int>(whole_scans(params.tp, ts_));
  p_ = params;
  filter_.redesign(ButterworthParams{params.filter_hz}, ts_);
  if (np != np_) {
    np_ = np;
    calm_ = 0;
    abs_e_.clear();
  }
}

double StictionSupervisor::window_max() const noexcept {
  // calm_ >= np_ guarantees the ring holds np_ values since the last clear().
  double m = 0.0;
  for (std::size_t age = 0; age < static_cast<std::size_t>(np_); ++age)
    m = std::max(m, abs_e_.newest(age));
  return m;
}

SupervisorOutput StictionSupervisor::step(double e) noexcept {
  SupervisorOutput out{state_, false, false};
  if (!std::isfinite(e)) return out;

  const double ef = filter_.step(e);
  d_ = (ef - ef_last_) / ts_;
  ef_last_ = ef;

  if (state_ == SupervisorState::kCompensating) {
    abs_e_.push(std::fabs(e));
    calm_ = std::fabs(d_) < p_.delta1 ? calm_ + 1 : 0;
    if (calm_ >= np_) {
      delta2_ = std::max(p_.delta2_margin * window_max(), p_.delta2_min);
      state_ = SupervisorState::kHold;
      high_ = 0;
      out.entered_hold = true;
    }
  } else {
    high_ = std::fabs(e) >= delta2_ ? high_ + 1 : 0;
    if (high_ >= p_.n_r) {
      state_ = SupervisorState::kCompensating;
      calm_ = 0;
      out.left_hold = true;
    }
  }
  out.state = state_;
  return out;
}

}  // namespace stiction::control
