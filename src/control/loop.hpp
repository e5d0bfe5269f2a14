// One control loop: PI + pulse compensation + supervisor + fail-safe + indexes.
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include "common/numeric.hpp"
#include "control/banded_supervisor.hpp"
#include "control/constant_reinforcement.hpp"
#include "control/knocker.hpp"
#include "control/mode.hpp"
#include "control/oscillation_detector.hpp"
#include "control/performance_indexes.hpp"
#include "control/pi_controller.hpp"
#include "control/retained_loop.hpp"
#include "control/stiction_supervisor.hpp"

namespace stiction::control {

/// Set points a loop accepts (config, control socket, field commands), %.
inline constexpr Interval kSetPointRange = closed(-100, 200);
/// OPs an operator or the configuration may give (manual, fail-safe, shutdown), %.
inline constexpr Interval kOpRange = closed(0, 100);

struct FailsafeParams {
  static constexpr Interval kRecoveryRange = closed(0, 3600);  ///< recovery, s

  enum class Action : std::uint8_t { kHoldLast, kFixed };
  Action action = Action::kHoldLast;  ///< what OP does in FAILSAFE
  double op = 0.0;                    ///< OP for kFixed, %; kOpRange, within the PI limits
  double recovery = 1.0;  ///< valid PV needed before leaving FAILSAFE, s; kRecoveryRange
};

struct LoopParams {
  static constexpr Interval kScanPeriodRange = closed(0.001, 10);  ///< ts, s
  static constexpr Interval kFcRatioRange = open_closed(0, 20);
  static constexpr Interval kFrequencyRange = closed(0, 1000);  ///< f_osc, Hz (and below 0.45/Ts)
  static constexpr Interval kFallbackFrequencyRange = open_closed(0, 1000);  ///< f_osc_fallback, Hz

  double ts = 0.1;  ///< scan period, s; kScanPeriodRange; firmware 0.1, paper simulations 0.05
  PiParams pi;
  KnockerParams knocker;
  ConstantReinforcementParams cr;
  /// filter_hz is not used as given: the loop sets it to fc_ratio * f_osc when a
  /// supervised mode starts.
  SupervisorParams supervisor;
  BandedParams banded;  ///< the banded modes' noise band (with supervisor's delta1, tp, n_r)
  double f_osc = 0.0;   ///< limit-cycle frequency, Hz; 0 = measured in "pi"; kFrequencyRange, with
                        ///< fc below 0.45/Ts
  double f_osc_fallback = 0.3;  ///< used when f_osc = 0 and nothing was measured yet, Hz
  double fc_ratio = 2.0;        ///< error-filter cutoff / f_osc; kFcRatioRange; paper 2
  OscillationDetectorParams detector;
  ReversalCounterParams vr;
  FailsafeParams failsafe;
};

/// The first problem found in a LoopParams: block, field and what is wrong.
struct ParamError {
  std::string_view block;  ///< "loop", "pi", "knocker", "cr", "supervisor", "banded", "detector",
                           ///< "vr", "failsafe"
  std::string_view key;    ///< field within the block, as the config key spells it
  std::string_view what;   ///< what was expected; empty when there is no error
  const Interval* range = nullptr;  ///< the field's valid range, if that is the problem
  explicit operator bool() const noexcept { return !what.empty(); }
};

/// "kc must be in (0, 1000]", or `what` as it stands.
[[nodiscard]] std::string text(const ParamError& e);

[[nodiscard]] ParamError validate(const LoopParams& p) noexcept;

struct LoopInput {
  double sp;  ///< set point, %
  double pv;  ///< measured process value, %
  PvQuality quality = PvQuality::kGood;
  double position = kNaN;  ///< measured stem position, % (NaN: not available)
};

struct LoopOutput {
  double op;        ///< controller output to the valve, %, within the PI limits
  double uc;        ///< PI output, %
  double pulse;     ///< compensation added to uc this scan, %
  double e;         ///< SP - PV, % (last valid value in FAILSAFE)
  LoopState state;  ///< state after this scan
};

/// Data flow per scan (mode permitting):
///
///     e = SP - PV -> PI -> uc -> + pulse (Knocker eq. 3 / CR eq. 4) -> clamp -> OP
///              \-> supervisor (filter, |d| window, delta2) -> HOLD: uc frozen, pulse 0
///
/// The banded modes use BandedSupervisor in place of the paper's (HOLD only
/// with the filtered error inside the measured noise band); all else is the same.
/// - Mode changes are bumpless: the PI keeps (or tracks) its output; a pulse
///   generator is armed at the current uc; a supervised mode starts COMPENSATING.
///   The banded supervisor observes every good scan in the other modes
///   (BandedSupervisor::observe), so a banded mode entered straight from one
///   starts on its calm and band windows and holds at once if the valve is
///   already still within the noise band of set point; after a gap (FAILSAFE,
///   an uncertain PV, a banded mode) it starts with empty windows.
/// - The oscillation detector runs in "pi"; with f_osc = 0 its latest regular
///   period sets the error filter (fc = fc_ratio f_osc) when a supervised mode
///   starts, else f_osc_fallback does.
/// - A bad or non-finite PV or SP puts the loop in FAILSAFE (OP to the fail-safe
///   action, no pulses, PI tracking it); after `recovery` seconds of good PV the
///   mode resumes from the PI's tracked output. An uncertain PV holds OP without
///   integrating and without leaving the current state.
/// - step() never allocates, blocks or throws.
class Loop {
 public:
  /// Precondition: !validate(params).
  explicit Loop(const LoopParams& params, Mode mode = Mode::kPi) noexcept;

  LoopOutput step(const LoopInput& in) noexcept;

  /// Switch mode bumplessly (takes effect on the next step).
  void set_mode(Mode m) noexcept;
  /// OP used in manual mode, %; clamped to the PI limits.
  void set_manual_op(double op) noexcept;
  /// Retune without a bump. Refused (false) if invalid or the scan period changes.
  bool retune(const LoopParams& params) noexcept;
  /// Restart the "segment" indexes (the "total" ones run from construction).
  void reset_segment_indexes() noexcept { segment_.reset(); }

  /// What a warm restart needs (RetainedLoop), as of the last step.
  [[nodiscard]] RetainedLoop retained() const noexcept;
  /// Warm restart from `r` (normally before the first step), without a bump:
  /// - the PI tracks r.op with last error r.e, i.e. I = OP - Kc e (as
  ///   PiController::track), so uc = r.op and the first automatic step gives
  ///       OP(0) = r.op + Kc (e(0) - r.e) + Kc Ts/Ti e(0),
  ///   one velocity-form PI increment from the retained OP (a pulse under way
  ///   when it was saved is part of r.op: the valve was last told that);
  /// - r.mode starts on the next step as after set_mode(): a pulse generator is
  ///   armed at uc (no pulse in that step), a supervised mode starts
  ///   COMPENSATING (its window of a few seconds means nothing after a gap);
  /// - the manual OP, the measured frequency and the "total" indexes carry on
  ///   (PerformanceIndexes::restore); the "segment" ones restart.
  /// Returns false, changing nothing, if a value is not finite or out of its
  /// range (OP and manual OP are clamped to the PI limits).
  bool restore(const RetainedLoop& r) noexcept;

  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  [[nodiscard]] LoopState state() const noexcept { return state_; }
  [[nodiscard]] const LoopParams& params() const noexcept { return p_; }
  [[nodiscard]] IndexSnapshot total_indexes() const noexcept { return total_.snapshot(); }
  [[nodiscard]] IndexSnapshot segment_indexes() const noexcept { return segment_.snapshot(); }
  [[nodiscard]] const StictionSupervisor& supervisor() const noexcept { return supervisor_; }
  [[nodiscard]] const BandedSupervisor& banded_supervisor() const noexcept { return banded_; }
  [[nodiscard]] const OscillationDetector& detector() const noexcept { return detector_; }
  /// Oscillation frequency measured in "pi" (0 if none yet), Hz.
  [[nodiscard]] double measured_f_osc() const noexcept { return f_measured_; }
  /// Error-filter cutoff the supervisor uses now, Hz.
  [[nodiscard]] double filter_cutoff() const noexcept { return supervisor_.params().filter_hz; }
  [[nodiscard]] double manual_op() const noexcept { return manual_op_; }
  [[nodiscard]] double last_op() const noexcept { return op_; }

 private:
  [[nodiscard]] double compensation(double uc) noexcept;
  // The PI under a supervisor's decision: frozen in HOLD, stepping otherwise.
  double supervised_pi(const SupervisorOutput& sup, double e, bool& arm) noexcept;
  LoopOutput finish(const LoopInput& in, double e, double uc, double pulse) noexcept;

  LoopParams p_;
  PiController pi_;
  Knocker knocker_;
  ConstantReinforcement cr_;
  StictionSupervisor supervisor_;
  BandedSupervisor banded_;
  OscillationDetector detector_;
  PerformanceIndexes total_;
  PerformanceIndexes segment_;

  Mode mode_;
  bool mode_pending_ = true;  // enter_mode() due on the next good scan
  LoopState state_;
  double manual_op_ = 0.0;
  double op_ = 0.0;
  double held_uc_ = 0.0;
  double f_measured_ = 0.0;
  long good_scans_ = 0;          // consecutive good scans while in FAILSAFE
  bool banded_watched_ = false;  // the last scan fed banded_.observe() (no gap since)
  double failsafe_op_ = 0.0;
};

}  // namespace stiction::control
