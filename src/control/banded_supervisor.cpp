#include "control/banded_supervisor.hpp"

#include <algorithm>
#include <cmath>

#include "common/numeric.hpp"

namespace stiction::control {

ParamIssue BandedParams::validate(double ts) const noexcept {
  if (!(band_sigmas >= 0.1 && band_sigmas <= 10.0))
    return {"band_sigmas", "band_sigmas must be in [0.1, 10]"};
  if (!(exit_sigmas >= band_sigmas && exit_sigmas <= 20.0))
    return {"exit_sigmas", "exit_sigmas must be in [band_sigmas, 20]"};
  if (!(band_min >= 0.0 && band_min <= 100.0))
    return {"band_min", "band_min must be in [0, 100] %"};
  if (!(rearm_sigmas >= 1.0 && rearm_sigmas <= 100.0))
    return {"rearm_sigmas", "rearm_sigmas must be in [1, 100]"};
  if (!(offset_sigmas >= 0.1 && offset_sigmas <= 20.0))
    return {"offset_sigmas", "offset_sigmas must be in [0.1, 20]"};
  return noise.validate(ts);
}

BandedSupervisor::BandedSupervisor(const SupervisorParams& common, const BandedParams& banded,
                                   double ts) noexcept
    : p_(common),
      b_(banded),
      ts_(ts),
      np_(static_cast<int>(whole_scans(common.tp, ts))),
      filter_(ButterworthParams{common.filter_hz}, ts),
      noise_(banded.noise, ts) {}

void BandedSupervisor::reset(double e) noexcept {
  if (!std::isfinite(e)) e = 0.0;
  filter_.reset(e);
  ef_last_ = e;
  d_ = 0.0;
  state_ = SupervisorState::kCompensating;
  calm_ = 0;
  in_band_ = 0;
  out_ = 0;
  fast_ = 0;
}

void BandedSupervisor::retune(const SupervisorParams& common, const BandedParams& banded) noexcept {
  const int np = static_cast<int>(whole_scans(common.tp, ts_));
  p_ = common;
  b_ = banded;
  filter_.redesign(ButterworthParams{common.filter_hz}, ts_);
  noise_.retune(banded.noise);
  if (np != np_) {
    np_ = np;
    calm_ = 0;
    in_band_ = 0;
  }
}

double BandedSupervisor::scaled_band(double sigmas) const noexcept {
  // The floor scales with band_min as the entry band's (a quantised or noise-free PV).
  return std::max(sigmas * sigma_, b_.band_min * sigmas / b_.band_sigmas);
}

void BandedSupervisor::engage() noexcept {
  state_ = SupervisorState::kCompensating;
  out_ = 0;
  fast_ = 0;
}

bool BandedSupervisor::settled_on_set_point() const noexcept {
  // ef lags e by about 1/(2 pi fc) (0.8 s at 0.2 Hz): a PV still settling from
  // a slip early in the calm window, or an offset that ef's ripple hides,
  // shows in the quarter means first. The limit is the offset test's, narrowed
  // by the entry/exit ratio of the bands, so a HOLD the offset test would end
  // is not entered.
  const int q = std::max(np_ / 4, 1);
  const int quarters = std::min(np_ / q, 4);
  const double limit = scaled_band(b_.offset_sigmas * b_.band_sigmas / b_.exit_sigmas) * q;
  // calm_ >= np_ guarantees e_ holds the np_ values read here.
  std::size_t age = 0;
  for (int j = 0; j < quarters; ++j) {
    double sum = 0.0;
    for (int i = 0; i < q; ++i) sum += e_.newest(age++);
    if (!(std::fabs(sum) <= limit)) return false;
  }
  return true;
}

void BandedSupervisor::update(double e) noexcept {
  e_.push(e);
  const double ef = filter_.step(e);
  d_ = (ef - ef_last_) / ts_;
  ef_last_ = ef;
  noise_.push(e);
  sigma_ = noise_.sigma();
  band_ = std::max(b_.band_sigmas * sigma_, b_.band_min);
  exit_ = scaled_band(b_.exit_sigmas);
  if (state_ == SupervisorState::kCompensating) {
    calm_ = std::fabs(d_) < p_.delta1 ? calm_ + 1 : 0;
    in_band_ = std::fabs(ef) <= band_ ? in_band_ + 1 : 0;
  }
}

void BandedSupervisor::observe(double e) noexcept {
  if (!std::isfinite(e)) return;
  state_ = SupervisorState::kCompensating;  // watching never holds
  update(e);
}

SupervisorOutput BandedSupervisor::step(double e) noexcept {
  SupervisorOutput out{state_, false, false};
  if (!std::isfinite(e)) return out;

  update(e);
  const double ef = filter_.output();
  if (state_ == SupervisorState::kCompensating) {
    if (calm_ >= np_ && in_band_ >= np_ && noise_.ready() && settled_on_set_point()) {
      state_ = SupervisorState::kHold;
      out_ = 0;
      fast_ = 0;
      off_ = 0;
      held_n_ = 0;
      held_sum_ = 0.0;
      out.entered_hold = true;
    }
  } else {
    out_ = std::fabs(ef) > exit_ ? out_ + 1 : 0;
    fast_ = std::fabs(e) >= band_ + b_.rearm_sigmas * sigma_ ? fast_ + 1 : 0;
    held_sum_ += e;
    ++held_n_;
    const double offset = scaled_band(b_.offset_sigmas);
    off_ = held_n_ >= np_ && std::fabs(held_sum_) > offset * held_n_ ? off_ + 1 : 0;
    if (out_ >= p_.n_r || fast_ >= p_.n_r || off_ >= p_.n_r) {
      state_ = SupervisorState::kCompensating;
      calm_ = 0;
      in_band_ = 0;
      out.left_hold = true;
    }
  }
  out.state = state_;
  return out;
}

}  // namespace stiction::control
