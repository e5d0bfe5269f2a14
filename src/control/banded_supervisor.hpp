// A supervisor that holds only inside the measured noise band (beyond the paper).
#pragma once

#include "common/fixed_ring.hpp"
#include "common/param_issue.hpp"

#include "control/butterworth_lowpass.hpp"
#include "control/noise_sigma_estimator.hpp"
#include "control/stiction_supervisor.hpp"

namespace stiction::control {

/// What the banded supervisor adds to the paper's. SupervisorParams gives it
/// delta1, TP, N_R and the error-filter cutoff; delta2_margin and delta2_min are
/// not used.
struct BandedParams {
  // Bands from a sweep on the Table 3 grid (30 noise realizations per J):
  // against 1 / 1.5 / 4 they halve the reversals (VR 0.36 -> 0.24 of PI +
  // Knocker's) at the same IAE (0.71 -> 0.72): a band of 1 sigma rejected
  // most landings the noise alone could explain. With observe()/engage(),
  // offset_sigmas and the entry's quarter test the Table 3 medians are IAE
  // 0.58 / 0.57 and VR 0.22 / 0.21 (10 / 30 realizations); bands of 1.5 / 2
  // or 1 / 1.5 did no better (measured before the offset tests).
  double band_sigmas = 2.0;   ///< entry band = band_sigmas * sigma (measured noise); [0.1, 10]
  double exit_sigmas = 2.5;   ///< exit band = exit_sigmas * sigma; [band_sigmas, 20]
  double band_min = 0.02;     ///< floor on the entry band, %; [0, 100]; quantised or noise-free PV
  double rearm_sigmas = 2.0;  ///< fast re-arm at |e| >= entry band + rearm_sigmas sigma; [1, 100]
  // offset_sigmas 1.25: a held offset of 1.25 sigma leaves mean |e| = 1.35
  // sigma (0.27 % at sigma 0.2 %), and the entry's narrowed limit (1 sigma with
  // the default bands) keeps holds from starting there. The exit band alone
  // (2.5 sigma on ef, which keeps ~0.15 sigma of ripple) let holds 0.3-0.45 %
  // off set point stand on 15 of 30 noise seeds of the set-point run. Before
  // the entry's quarter test, short holds entered on a PV still settling from
  // a slip (seed 1: six of 0.8-2.75 s at 0.26-0.56 % mean |e|). offset_sigmas
  // 1.0 parks less in the set-point run but raised VR on Table 3 (0.27 against
  // 0.21 of PI + Knocker's, 30 realizations; 0.34-0.36 on other seeds).
  /// HOLD ends once its mean e exceeds offset_sigmas sigma, and is entered only
  /// with every quarter of the calm window within offset_sigmas * band_sigmas /
  /// exit_sigmas sigma; [0.1, 20]
  double offset_sigmas = 1.25;
  NoiseSigmaParams noise;  ///< window of the noise estimate (key noise_window, s)

  [[nodiscard]] ParamIssue validate(double ts) const noexcept;
};

/// The paper's supervisor freezes whatever error the loop has when the filtered
/// error stops moving, and keeps it while |e| stays below delta2 = the largest
/// |e| of the window: with noise, that accepts offsets up to the noise peaks
/// (Fig. 13: PV held 0.8 % off set point for 40 s). This one judges the held
/// error against the noise itself. Each scan, with e = SP - PV (measured):
///
///     ef(k) = Butterworth_fc(e)(k),   d(k) = (ef(k) - ef(k-1)) / Ts
///     sigma(k) = NoiseSigmaEstimator(e)(k)
///     entry band B_in  = max(band_sigmas sigma, band_min)
///     exit band  B_out = max(exit_sigmas sigma, band_min exit_sigmas / band_sigmas)
///
/// ef is the loop's mean error over roughly the last 1/fc seconds (the filter
/// averages the noise down to ~0.15 sigma at fc = 0.2 Hz, Ts = 0.05 s), so it
/// says how far off set point the valve sits; sigma is what the measurement
/// alone would give.
///
/// COMPENSATING -> HOLD on the scan where, over the last N_P = TP/Ts scans spent
/// in COMPENSATING, every |d| < delta1 (the paper's calm window) and every
/// |ef| <= B_in, the mean of e over each quarter of those N_P scans is within
/// B_q = max(q sigma, band_min q / band_sigmas) with q = offset_sigmas
/// band_sigmas / exit_sigmas, and the noise estimate is ready (its window is
/// full): calm and on set point within the noise. ef lags e (by ~1/(2 pi fc)),
/// so a PV still settling from a slip inside the window can pass the ef tests;
/// the quarter means see it (each has noise sigma / sqrt(N_P / 4), 0.3 sigma at
/// N_P = 40, so a loop on set point fails them rarely), and the narrowing by
/// band_sigmas / exit_sigmas is the bands' own hysteresis, so a HOLD is not
/// entered at an offset the offset test below would end it for.
/// HOLD -> COMPENSATING on the N_R-th consecutive scan with |ef| > B_out (the
/// held valve position leaves a mean error the noise does not explain; the
/// hysteresis B_out > B_in keeps a good hold from ending on the ripple of ef),
/// or on the N_R-th consecutive scan with |e| >= B_in + rearm_sigmas sigma (a
/// set-point step or a disturbance, seen without the filter's lag), or, once
/// the HOLD has lasted N_P scans, on the N_R-th consecutive scan with the mean
/// of e since HOLD began beyond max(offset_sigmas sigma, band_min offset_sigmas
/// / band_sigmas): the held offset, its noise averaged down to sigma / sqrt(n),
/// can be judged tighter than ef can without ending good holds on ripple. The
/// calm window then restarts empty.
///
/// The filter and the noise estimate run in both states; the noise estimate
/// survives reset() (the noise does not change with the mode). Outside a
/// banded mode the loop may feed observe(), which runs the filter, the noise
/// estimate and the calm and band windows without ever holding; engage() then
/// starts COMPENSATING on those windows, so a banded mode switched on while
/// the valve already sits still within the noise band of set point holds on
/// its first scan instead of knocking the valve off a good position (on the
/// Table 3 grid the PI phase before 300 s often leaves the stem stuck within
/// 0.1 % of it). After reset() the first HOLD comes at least TP, or one noise
/// window if the estimate is not yet ready, later.
///
/// A non-finite e is ignored: state, windows and counters stay. step() and
/// observe() are O(noise window) in memory moves, plus O(N_P) additions on the
/// scans where the entry's other tests pass (the noise estimate keeps its
/// window sorted: Loop::step takes about 0.2 us in every mode on a loaded 2-core
/// x86 box, where a median per scan took 1.4 us), never allocate and never throw.
class BandedSupervisor {
 public:
  /// Precondition: !common.validate(ts) && !banded.validate(ts).
  BandedSupervisor(const SupervisorParams& common, const BandedParams& banded, double ts) noexcept;

  /// Enter COMPENSATING with empty calm and band windows; the filter starts in
  /// steady state at e. The noise estimate is kept.
  void reset(double e) noexcept;

  /// Enter COMPENSATING keeping the filter, the noise estimate and the calm and
  /// band windows as observe() left them: HOLD may come on the next step().
  /// Precondition: observe() was called on every scan since the loop last
  /// stepped this supervisor or reset it (else the windows describe a gap).
  void engage() noexcept;

  SupervisorOutput step(double e) noexcept;

  /// One scan outside a banded mode: filter, noise estimate and the calm and
  /// band windows as step() in COMPENSATING, with no state change (O(noise
  /// window), as step()). A non-finite e is ignored.
  void observe(double e) noexcept;

  /// Retune (thresholds, window, filter, bands). The windows restart if TP
  /// changed, the noise estimate if its window did.
  void retune(const SupervisorParams& common, const BandedParams& banded) noexcept;

  [[nodiscard]] SupervisorState state() const noexcept { return state_; }
  [[nodiscard]] double entry_band() const noexcept { return band_; }  ///< B_in, %, last scan
  [[nodiscard]] double exit_band() const noexcept { return exit_; }   ///< B_out, %, last scan
  [[nodiscard]] double sigma() const noexcept { return sigma_; }      ///< %, last scan
  [[nodiscard]] bool noise_ready() const noexcept { return noise_.ready(); }
  [[nodiscard]] double last_d() const noexcept { return d_; }  ///< %/s
  [[nodiscard]] double filtered_error() const noexcept { return filter_.output(); }
  [[nodiscard]] const SupervisorParams& params() const noexcept { return p_; }
  [[nodiscard]] const BandedParams& banded_params() const noexcept { return b_; }

 private:
  SupervisorParams p_;
  BandedParams b_;
  double ts_;
  int np_;  // calm window in scans
  ButterworthLowpass filter_;
  NoiseSigmaEstimator noise_;
  // Filter, noise estimate, bands and the COMPENSATING windows for one finite e.
  void update(double e) noexcept;
  // max(sigmas sigma, band_min sigmas / band_sigmas): the exit and offset thresholds.
  [[nodiscard]] double scaled_band(double sigmas) const noexcept;
  // The entry's offset test on the last N_P values of e (O(N_P), only when the
  // calm and band windows are full).
  [[nodiscard]] bool settled_on_set_point() const noexcept;

  SupervisorState state_ = SupervisorState::kCompensating;
  double ef_last_ = 0.0;
  double d_ = 0.0;
  double sigma_ = 0.0;
  double band_ = 0.0;
  double exit_ = 0.0;
  int calm_ = 0;           // consecutive COMPENSATING scans with |d| < delta1
  int in_band_ = 0;        // consecutive COMPENSATING scans with |ef| <= B_in
  int out_ = 0;            // consecutive HOLD scans with |ef| > B_out
  int fast_ = 0;           // consecutive HOLD scans with |e| >= B_in + rearm_sigmas sigma
  int off_ = 0;            // consecutive HOLD scans with |mean e of the HOLD| > offset_sigmas sigma
  int held_n_ = 0;         // scans of this HOLD
  double held_sum_ = 0.0;  // sum of e over them
  FixedRing<double, SupervisorParams::kMaxWindow> e_;  // the last e values
};

}  // namespace stiction::control
