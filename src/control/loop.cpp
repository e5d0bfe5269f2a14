#include "control/loop.hpp"

#include <algorithm>
#include <utility>

#include "common/numeric.hpp"

namespace stiction::control {
namespace {

ParamError check(std::string_view block, ParamIssue issue) noexcept {
  if (!issue) return {};
  return ParamError{block, issue.key, issue.what, issue.range};
}

ParamError check(std::string_view block, const char* key, const char* what) noexcept {
  return ParamError{block, key, what};
}

// The error-filter cutoff for a supervised mode, kept below the filter's limit.
double filter_cutoff(const LoopParams& p, double f_measured) noexcept {
  const double f = p.f_osc > 0 ? p.f_osc : (f_measured > 0 ? f_measured : p.f_osc_fallback);
  return std::min(p.fc_ratio * f, 0.449 / p.ts);
}

}  // namespace

ParamError validate(const LoopParams& p) noexcept {
  if (!LoopParams::kScanPeriodRange.contains(p.ts))
    return check("loop", out_of_range("ts", LoopParams::kScanPeriodRange));
  if (auto e = check("pi", p.pi.validate(p.ts))) return e;
  if (auto e = check("knocker", p.knocker.validate(p.ts))) return e;
  if (auto e = check("cr", p.cr.validate())) return e;
  if (!LoopParams::kFcRatioRange.contains(p.fc_ratio))
    return check("supervisor", out_of_range("fc_ratio", LoopParams::kFcRatioRange));
  if (!LoopParams::kFrequencyRange.contains(p.f_osc))
    return check("supervisor", out_of_range("f_osc", LoopParams::kFrequencyRange));
  if (!LoopParams::kFallbackFrequencyRange.contains(p.f_osc_fallback))
    return check("supervisor", out_of_range("f_osc_fallback", LoopParams::kFallbackFrequencyRange));
  const double nyquist_guard = 0.45 / p.ts;
  if (!(p.f_osc >= 0 && p.fc_ratio * p.f_osc < nyquist_guard))
    return check("supervisor", "f_osc", "f_osc must be >= 0 with fc_ratio * f_osc below 0.45/ts");
  if (!(p.f_osc_fallback > 0 && p.fc_ratio * p.f_osc_fallback < nyquist_guard))
    return check("supervisor", "f_osc_fallback",
                 "f_osc_fallback must be > 0 with fc_ratio * it below 0.45/ts");
  SupervisorParams s = p.supervisor;
  s.filter_hz = filter_cutoff(p, 0.0);
  if (auto e = check("supervisor", s.validate(p.ts))) return e;
  if (auto e = check("banded", p.banded.validate(p.ts))) return e;
  if (auto e = check("detector", p.detector.validate(p.ts))) return e;
  if (auto e = check("vr", p.vr.validate(p.ts))) return e;
  if (!(p.failsafe.op >= p.pi.out_min && p.failsafe.op <= p.pi.out_max))
    return check("failsafe", "op", "op must be within the PI output limits");
  if (!FailsafeParams::kRecoveryRange.contains(p.failsafe.recovery))
    return check("failsafe", out_of_range("recovery", FailsafeParams::kRecoveryRange));
  return {};
}

std::string text(const ParamError& e) {
  return text(ParamIssue{e.key.data(), e.what.data(), e.range});
}

namespace {
SupervisorParams with_cutoff(const LoopParams& p, double f_measured) noexcept {
  SupervisorParams s = p.supervisor;
  s.filter_hz = filter_cutoff(p, f_measured);
  return s;
}
}  // namespace

Loop::Loop(const LoopParams& params, Mode mode) noexcept
    : p_(params),
      pi_(params.pi, params.ts),
      knocker_(params.knocker, params.ts),
      cr_(params.cr),
      supervisor_(with_cutoff(params, 0.0), params.ts),
      banded_(with_cutoff(params, 0.0), params.banded, params.ts),
      detector_(params.detector, params.ts),
      total_(params.vr, params.ts),
      segment_(params.vr, params.ts),
      mode_(mode),
      state_(mode == Mode::kManual ? LoopState::kManual : LoopState::kPi) {
  pi_.reset(params.pi.out_min);
  op_ = pi_.output();
  manual_op_ = op_;
}

void Loop::set_mode(Mode m) noexcept {
  if (m == mode_) return;
  if (m == Mode::kManual) manual_op_ = op_;
  mode_ = m;
  mode_pending_ = true;
  segment_.reset();
}

void Loop::set_manual_op(double op) noexcept {
  if (std::isfinite(op)) manual_op_ = clamp(op, p_.pi.out_min, p_.pi.out_max);
}

bool Loop::retune(const LoopParams& params) noexcept {
  if (validate(params) || params.ts != p_.ts) return false;
  const bool schedule_changed =
      params.knocker.hk != p_.knocker.hk || params.knocker.tau != p_.knocker.tau;
  const bool detector_changed = !(params.detector == p_.detector);
  const ReversalCounterParams vr = p_.vr;  // VR counting is fixed for the loop's life
  p_ = params;
  p_.vr = vr;
  pi_.retune(p_.pi);
  if (schedule_changed) {
    knocker_.retune(p_.knocker, p_.ts);
    knocker_.reset(pi_.output());
  } else {
    knocker_.set_amplitude(p_.knocker.a);
  }
  cr_.retune(p_.cr);
  supervisor_.retune(with_cutoff(p_, f_measured_));
  banded_.retune(with_cutoff(p_, f_measured_), p_.banded);
  if (detector_changed) detector_ = OscillationDetector(p_.detector, p_.ts);
  return true;
}

RetainedLoop Loop::retained() const noexcept {
  return RetainedLoop{mode_,      op_,         pi_.integrator(), pi_.last_error(),
                      manual_op_, f_measured_, total_.snapshot()};
}

bool Loop::restore(const RetainedLoop& r) noexcept {
  const bool finite = std::isfinite(r.op) && std::isfinite(r.integrator) && std::isfinite(r.e) &&
                      std::isfinite(r.manual_op);
  const bool frequency_ok = LoopParams::kFrequencyRange.contains(r.f_measured);
  if (!finite || !frequency_ok) return false;
  const double op = clamp(r.op, p_.pi.out_min, p_.pi.out_max);
  if (!total_.restore(r.total, op)) return false;
  // A measured frequency the error filter cannot use is dropped (fallback then).
  f_measured_ = p_.fc_ratio * r.f_measured < 0.45 / p_.ts ? r.f_measured : 0.0;
  op_ = pi_.track(op, r.e);
  held_uc_ = failsafe_op_ = op_;
  manual_op_ = clamp(r.manual_op, p_.pi.out_min, p_.pi.out_max);
  segment_.reset();
  mode_ = r.mode;
  mode_pending_ = true;
  state_ = mode_ == Mode::kManual ? LoopState::kManual : LoopState::kPi;
  good_scans_ = 0;
  banded_watched_ = false;  // a warm restart is a gap: a banded mode starts afresh
  return true;
}

double Loop::compensation(double uc) noexcept {
  if (uses_knocker(mode_)) return knocker_.step(uc);
  if (uses_cr(mode_)) return cr_.step(uc);
  return 0.0;
}

double Loop::supervised_pi(const SupervisorOutput& sup, double e, bool& arm) noexcept {
  if (sup.state == SupervisorState::kHold) {
    if (sup.entered_hold) held_uc_ = pi_.output();
    state_ = LoopState::kHold;
    return pi_.track(held_uc_, e);
  }
  arm = arm || sup.left_hold;
  state_ = LoopState::kCompensating;
  return pi_.step(e);
}

LoopOutput Loop::finish(const LoopInput& in, double e, double uc, double pulse) noexcept {
  const double op = state_ == LoopState::kFailsafe
                        ? failsafe_op_
                        : clamp(uc + pulse, p_.pi.out_min, p_.pi.out_max);
  op_ = op;
  const IndexSample s{e,
                      std::isfinite(in.position) ? in.position : op,
                      op,
                      pulse,
                      state_ == LoopState::kHold,
                      state_ == LoopState::kFailsafe};
  total_.step(s);
  segment_.step(s);
  return LoopOutput{op, uc, pulse, e, state_};
}

LoopOutput Loop::step(const LoopInput& in) noexcept {
  const bool valid = in.quality != PvQuality::kBad && std::isfinite(in.pv) && std::isfinite(in.sp);
  if (!valid) {
    if (state_ != LoopState::kFailsafe) {
      failsafe_op_ = p_.failsafe.action == FailsafeParams::Action::kHoldLast
                         ? op_
                         : clamp(p_.failsafe.op, p_.pi.out_min, p_.pi.out_max);
      state_ = LoopState::kFailsafe;
    }
    good_scans_ = 0;
    return finish(in, kNaN, pi_.track(failsafe_op_, kNaN), 0.0);
  }

  // Only an unbroken run of observe() calls up to the last scan lets a banded
  // mode start on the windows it built (every early return below breaks it).
  const bool watched = std::exchange(banded_watched_, false);
  const double e = in.sp - in.pv;
  if (state_ == LoopState::kFailsafe) {
    ++good_scans_;
    if (static_cast<double>(good_scans_) * p_.ts < p_.failsafe.recovery - 1e-9)
      return finish(in, e, pi_.track(failsafe_op_, e), 0.0);
    mode_pending_ = true;  // resume the mode from the tracked output
    state_ = LoopState::kPi;
  }
  if (in.quality == PvQuality::kUncertain) {
    // Confirming a fault: keep OP, keep the state, do not integrate.
    const double keep = state_ == LoopState::kHold ? held_uc_ : op_;
    return finish(in, e, pi_.track(keep, e), 0.0);
  }

  bool arm = std::exchange(mode_pending_, false);
  if (arm && is_banded(mode_)) {
    banded_.retune(with_cutoff(p_, f_measured_), p_.banded);
    if (watched)
      banded_.engage();  // a valve already still on set point is held, not knocked off
    else
      banded_.reset(e);
  } else if (arm && is_supervised(mode_)) {
    supervisor_.retune(with_cutoff(p_, f_measured_));
    supervisor_.reset(e);
  }
  if (!is_banded(mode_)) {
    banded_.observe(e);
    banded_watched_ = true;
  }
  if (arm && (mode_ == Mode::kPi || mode_ == Mode::kAuto)) detector_.reset();

  double uc = 0.0;
  double pulse = 0.0;
  switch (mode_) {
    case Mode::kManual:
      uc = pi_.track(manual_op_, e);
      state_ = LoopState::kManual;
      break;
    case Mode::kPi:
    case Mode::kAuto:  // commissioning::AutoLoop maps auto to the mode it needs
      uc = pi_.step(e);
      detector_.step(e);
      if (detector_.oscillating() && detector_.frequency_hz() != f_measured_) {
        f_measured_ = detector_.frequency_hz();
        // The banded supervisor watches with the filter it will hold with.
        banded_.retune(with_cutoff(p_, f_measured_), p_.banded);
      }
      state_ = LoopState::kPi;
      break;
    case Mode::kPiKnocker:
    case Mode::kPiCr:
      uc = pi_.step(e);
      state_ = LoopState::kCompensating;
      break;
    case Mode::kProposedKnocker:
    case Mode::kProposedCr:
      uc = supervised_pi(supervisor_.step(e), e, arm);
      break;
    case Mode::kBandedKnocker:
    case Mode::kBandedCr:
      uc = supervised_pi(banded_.step(e), e, arm);
      break;
  }
  if (state_ == LoopState::kCompensating) {
    if (arm) {
      knocker_.reset(uc);
      cr_.reset(uc);
    } else {
      pulse = compensation(uc);
    }
  }
  return finish(in, e, uc, pulse);
}

}  // namespace stiction::control
