#include "config/control_keys.hpp"

namespace stiction::config {

using control::FailsafeParams;
using control::LoopParams;
using B = Block<LoopParams>;
constexpr Reload kLive = Reload::kLive;
constexpr Reload kRestart = Reload::kRestart;

namespace {

B pi_block() {
  return B{"pi",
           "The PI controller Gc(s) = Kc (1 + 1/(Ti s)), position form with a backward-Euler "
           "integral, integrator clamping at the output limits, bumpless tracking.",
           {
               real<LoopParams>(
                   "kc", "%/%", control::PiParams::kKcRange, kLive,
                   "proportional gain (paper: 1.74 simulation, 1.3 pilot plant)",
                   [](auto& p) -> auto& { return p.pi.kc; }),
               real<LoopParams>(
                   "ti", "s", control::PiParams::kTiRange, kLive,
                   "integral time (paper: 1.14 simulation, 0.62 pilot plant)",
                   [](auto& p) -> auto& { return p.pi.ti; }),
               real<LoopParams>(
                   "out_min", "%", control::PiParams::kOutputRange, kLive, "lower output limit",
                   [](auto& p) -> auto& { return p.pi.out_min; }),
               real<LoopParams>(
                   "out_max", "%", control::PiParams::kOutputRange, kLive, "upper output limit",
                   [](auto& p) -> auto& { return p.pi.out_max; }),
           }};
}

B knocker_block() {
  return B{"knocker",
           "Haegglund's Knocker (eq. 3): a pulse of width tau every hk seconds, of amplitude a "
           "in the direction the PI output moved since the previous pulse. hk and tau must be "
           "whole multiples of the scan period.",
           {
               real<LoopParams>(
                   "hk", "s", control::KnockerParams::kTimeRange, kLive,
                   "time between pulse onsets (paper: 0.5 simulation, 0.6 pilot)",
                   [](auto& p) -> auto& { return p.knocker.hk; }),
               real<LoopParams>(
                   "tau", "s", control::KnockerParams::kTimeRange, kLive,
                   "pulse width, shorter than hk (paper: 0.2 simulation, 0.3 pilot)",
                   [](auto& p) -> auto& { return p.knocker.tau; }),
               real<LoopParams>(
                   "a", "%", control::KnockerParams::kAmplitudeRange, kLive,
                   "pulse amplitude (paper: 0.9 S/2, i.e. 7.2 for S = 16 %)",
                   [](auto& p) -> auto& { return p.knocker.a; }),
           }};
}

B cr_block() {
  return B{"cr",
           "Constant reinforcement (eq. 4): gamma * sign(uc(k) - uc(k-1)) added every scan.",
           {
               real<LoopParams>(
                   "gamma", "%", control::ConstantReinforcementParams::kGammaRange, kLive,
                   "reinforcement (paper: S/2, i.e. 8 for S = 16 %)",
                   [](auto& p) -> auto& { return p.cr.gamma; }),
           }};
}

B supervisor_block() {
  return B{"supervisor",
           "The proposed method's supervisor: HOLD after a window TP of calm filtered error "
           "(|d ef/dt| < delta1), back to COMPENSATING after n_r scans with |e| >= delta2.",
           {
               real<LoopParams>(
                   "delta1", "%/s", control::SupervisorParams::kDelta1Range, kLive,
                   "threshold on |d ef/dt| (paper: 0.3 simulation, 0.4 pilot)",
                   [](auto& p) -> auto& { return p.supervisor.delta1; }),
               real<LoopParams>(
                   "tp", "s", control::SupervisorParams::kWindowRange, kLive,
                   "observation window, whole scans, at most 4096 (paper: 4 hk)",
                   [](auto& p) -> auto& { return p.supervisor.tp; }),
               real<LoopParams>(
                   "delta2_margin", "", control::SupervisorParams::kMarginRange, kLive,
                   "delta2 = margin * max|e| over the window (paper: 1.0 sim., 1.2 pilot)",
                   [](auto& p) -> auto& { return p.supervisor.delta2_margin; }),
               real<LoopParams>(
                   "delta2_min", "%", control::SupervisorParams::kDelta2MinRange, kLive,
                   "floor on delta2, keeps a noise-free loop in HOLD",
                   [](auto& p) -> auto& { return p.supervisor.delta2_min; }),
               integer<LoopParams>(
                   "n_r", "scans", control::SupervisorParams::kRearmRange, kLive,
                   "consecutive scans with |e| >= delta2 that end HOLD (paper: 4)",
                   [](auto& p) -> auto& { return p.supervisor.n_r; }),
               real<LoopParams>(
                   "f_osc", "Hz", LoopParams::kFrequencyRange, kLive,
                   "limit-cycle frequency for the error filter; 0 = measure it in pi mode",
                   [](auto& p) -> auto& { return p.f_osc; }),
               real<LoopParams>(
                   "f_osc_fallback", "Hz", LoopParams::kFallbackFrequencyRange, kLive,
                   "used when f_osc = 0 and no oscillation was measured yet",
                   [](auto& p) -> auto& { return p.f_osc_fallback; }),
               real<LoopParams>(
                   "fc_ratio", "", LoopParams::kFcRatioRange, kLive,
                   "error-filter cutoff / f_osc (paper: 2)",
                   [](auto& p) -> auto& { return p.fc_ratio; }),
           }};
}

B banded_block() {
  return B{
      "banded",
      "The banded modes' supervisor (banded+knocker, banded+cr; beyond the paper): HOLD only "
      "when the calm window of [supervisor] also finds the filtered error within a band set by "
      "the PV noise measured on line, and back to COMPENSATING when the held filtered error "
      "leaves it. Uses delta1, tp, n_r, f_osc and fc_ratio of [supervisor].",
      {
          real<LoopParams>(
              "band_sigmas", "", closed(0.1, 10), kLive,
              "entry band: HOLD needs the filtered error within band_sigmas * the measured noise "
              "sigma",
              [](auto& p) -> auto& { return p.banded.band_sigmas; }),
          real<LoopParams>(
              "exit_sigmas", "", closed(0.1, 20), kLive,
              "exit band: HOLD ends once the filtered error leaves exit_sigmas * sigma (>= "
              "band_sigmas)",
              [](auto& p) -> auto& { return p.banded.exit_sigmas; }),
          real<LoopParams>(
              "band_min", "%", closed(0, 100), kLive,
              "floor on the entry band (the exit band's scales with it), for a quantised or "
              "noise-free PV",
              [](auto& p) -> auto& { return p.banded.band_min; }),
          real<LoopParams>(
              "rearm_sigmas", "", closed(1, 100), kLive,
              "leave HOLD after n_r scans with the error beyond entry band + rearm_sigmas * sigma "
              "(set-point steps, disturbances)",
              [](auto& p) -> auto& { return p.banded.rearm_sigmas; }),
          real<LoopParams>(
              "offset_sigmas", "", closed(0.1, 20), kLive,
              "leave HOLD after n_r scans with the mean error of the HOLD beyond offset_sigmas * "
              "sigma (checked from tp on); enter only with every quarter of the calm window's "
              "mean error within offset_sigmas * band_sigmas / exit_sigmas * sigma",
              [](auto& p) -> auto& { return p.banded.offset_sigmas; }),
          real<LoopParams>(
              "noise_window", "s", open_closed(0, 1e5), kLive,
              "span of the noise estimate (median absolute second difference of e), 8 to 1024 "
              "scans, whole scans",
              [](auto& p) -> auto& { return p.banded.noise.window; }),
      }};
}

B detector_block() {
  return B{
      "detector",
      "On-line limit-cycle detection in pi mode: upward zero crossings of the error beyond "
      "a hysteresis band; regular periods give f_osc.",
      {
          real<LoopParams>(
              "hysteresis", "%", control::OscillationDetectorParams::kHysteresisRange, kLive,
              "band the error must leave on both sides for a crossing to count",
              [](auto& p) -> auto& { return p.detector.hysteresis; }),
          integer<LoopParams>(
              "cycles", "", control::OscillationDetectorParams::kCyclesRange, kLive,
              "periods averaged", [](auto& p) -> auto& { return p.detector.cycles; }),
          real<LoopParams>(
              "max_cv", "", control::OscillationDetectorParams::kMaxCvRange, kLive,
              "largest std/mean of the periods still called regular",
              [](auto& p) -> auto& { return p.detector.max_cv; }),
          real<LoopParams>(
              "min_period", "s", control::OscillationDetectorParams::kPeriodRange, kLive,
              "shortest period accepted (more than 2 scans)",
              [](auto& p) -> auto& { return p.detector.min_period; }),
          real<LoopParams>(
              "max_period", "s", control::OscillationDetectorParams::kPeriodRange, kLive,
              "longest period accepted", [](auto& p) -> auto& { return p.detector.max_period; }),
          real<LoopParams>(
              "min_mean_error", "%", control::OscillationDetectorParams::kMeanErrorRange, kLive,
              "smallest mean |e| per period called an oscillation",
              [](auto& p) -> auto& { return p.detector.min_mean_error; }),
      }};
}

B vr_block() {
  return B{"vr",
           "Valve reversal count: the position is low-pass filtered (2nd-order Butterworth) and a "
           "reversal counts once it has come back by more than the hysteresis.",
           {
               real<LoopParams>(
                   "filter_hz", "Hz", control::ReversalCounterParams::kFilterRange, kRestart,
                   "cutoff of the position filter, below 0.45/ts",
                   [](auto& p) -> auto& { return p.vr.filter_hz; }),
               real<LoopParams>(
                   "hysteresis", "%", control::ReversalCounterParams::kHysteresisRange, kRestart,
                   "travel in the new direction before a reversal counts",
                   [](auto& p) -> auto& { return p.vr.hysteresis; }),
           }};
}

B failsafe_block() {
  return B{"failsafe",
           "What the loop does on an invalid PV (NaN, out of range, stale, backend fault).",
           {
               choice<LoopParams, FailsafeParams::Action>(
                   "action",
                   {{"hold", FailsafeParams::Action::kHoldLast},
                    {"fixed", FailsafeParams::Action::kFixed}},
                   kLive, "hold the last OP, or drive OP to `op`",
                   [](auto& p) -> auto& { return p.failsafe.action; }),
               real<LoopParams>(
                   "op", "%", control::kOpRange, kLive, "OP for action = fixed",
                   [](auto& p) -> auto& { return p.failsafe.op; }),
               real<LoopParams>(
                   "recovery", "s", FailsafeParams::kRecoveryRange, kLive,
                   "valid PV needed before leaving FAILSAFE",
                   [](auto& p) -> auto& { return p.failsafe.recovery; }),
           }};
}

}  // namespace

const std::vector<B>& control_blocks() {
  static const std::vector<B> blocks{pi_block(),         knocker_block(), cr_block(),
                                     supervisor_block(), banded_block(),  detector_block(),
                                     vr_block(),         failsafe_block()};
  return blocks;
}

const B* control_block(std::string_view name) {
  for (const B& b : control_blocks())
    if (b.name == name) return &b;
  return nullptr;
}

}  // namespace stiction::config
