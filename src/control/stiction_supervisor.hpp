// The supervisor of the proposed method (the paper's Figures 5 and 6).
#pragma once

#include <cstdint>

#include "common/fixed_ring.hpp"
#include "common/param_issue.hpp"

#include "control/butterworth_lowpass.hpp"

namespace stiction::control {

enum class SupervisorState : std::uint8_t {
  kCompensating,  ///< PI in automatic, pulses on
  kHold,          ///< PI output frozen, pulses off
};

struct SupervisorParams {
  /// Largest window the supervisor can hold, in scans (memory is fixed at build).
  static constexpr int kMaxWindow = 4096;
  static constexpr Interval kDelta1Range = open_closed(0, 1000);
  static constexpr Interval kWindowRange = open_closed(0, 3600);  ///< tp, s (then whole scans)
  static constexpr Interval kMarginRange = closed(0.1, 10);
  static constexpr Interval kDelta2MinRange = closed(0, 100);
  static constexpr Interval kRearmRange = closed(1, 1000);  ///< n_r, scans

  double delta1 = 0.3;  ///< |d(ef)/dt| threshold, %/s; kDelta1Range; paper 0.3 sim., 0.4 pilot
  double tp = 2.0;      ///< observation window TP, s; whole multiple of Ts,
                        ///< 2..kMaxWindow scans; paper 4 hk
  double delta2_margin =
      1.0;  ///< delta2 = margin * max|e| over the window; kMarginRange; paper 1.0/1.2
  double delta2_min =
      0.0;                 ///< floor on delta2, %; kDelta2MinRange; keeps a noise-free loop in HOLD
  int n_r = 4;             ///< consecutive scans with |e| >= delta2 that end HOLD; kRearmRange
  double filter_hz = 0.6;  ///< error-filter cutoff fc, Hz; (0, 0.45/Ts); paper 2 f_osc

  [[nodiscard]] ParamIssue validate(double ts) const noexcept;
};

/// One scan's decision.
struct SupervisorOutput {
  SupervisorState state;
  bool entered_hold;  ///< this scan moved COMPENSATING -> HOLD
  bool left_hold;     ///< this scan moved HOLD -> COMPENSATING
};

/// Each scan, with e = SP - PV (measured):
///
///     ef(k) = Butterworth_fc(e)(k),   d(k) = (ef(k) - ef(k-1)) / Ts
///
/// COMPENSATING -> HOLD on the scan where the last N_P = TP/Ts scans spent in
/// COMPENSATING all had |d| < delta1 (so never earlier than N_P scans after
/// entering); then delta2 = max(delta2_margin * max|e| over those N_P scans,
/// delta2_min).
/// HOLD -> COMPENSATING on the N_R-th consecutive scan with |e| >= delta2; the
/// window then restarts empty.
/// The filter runs in both states, so d is continuous across transitions. A
/// non-finite e is ignored: the state, window and counters do not change.
class StictionSupervisor {
 public:
  /// Precondition: !params.validate(ts).
  StictionSupervisor(const SupervisorParams& params, double ts) noexcept;

  /// Enter COMPENSATING with an empty window; the filter starts in steady state at e.
  void reset(double e) noexcept;

  SupervisorOutput step(double e) noexcept;

  /// Retune (thresholds, window, filter). The window restarts if TP changed.
  void retune(const SupervisorParams& params) noexcept;

  [[nodiscard]] SupervisorState state() const noexcept { return state_; }
  [[nodiscard]] double delta2() const noexcept { return delta2_; }
  [[nodiscard]] double last_d() const noexcept { return d_; }
  [[nodiscard]] double filtered_error() const noexcept { return filter_.output(); }
  [[nodiscard]] const SupervisorParams& params() const noexcept { return p_; }

 private:
  [[nodiscard]] double window_max() const noexcept;

  SupervisorParams p_;
  double ts_;
  int np_;  // window length in scans
  ButterworthLowpass filter_;
  SupervisorState state_ = SupervisorState::kCompensating;
  double ef_last_ = 0.0;
  double d_ = 0.0;
  double delta2_ = 0.0;
  int calm_ = 0;  // consecutive COMPENSATING scans with |d| < delta1
  int high_ = 0;  // consecutive HOLD scans with |e| >= delta2
  FixedRing<double, SupervisorParams::kMaxWindow> abs_e_;  // |e| of the COMPENSATING scans
};

}  // namespace stiction::control
