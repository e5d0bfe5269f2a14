// NAMUR NE43: what a 4-20 mA loop current says about the measurement, and
// the confirmation time before a failure signal is declared a fault.
#pragma once

#include <cstdint>
#include <string_view>

namespace stiction::hal::analog {

/// NE43 signal levels, mA. A current exactly at an edge belongs to the band the
/// edge's comment names (compared with kNe43EdgeTolerance, so a current that is
/// nominally at an edge after scale/offset arithmetic lands where it should).
inline constexpr double kNe43FailureLow = 3.6;    ///< at or below: failure (wire break, low)
inline constexpr double kNe43RangeLow = 3.8;      ///< at or above: valid measurement
inline constexpr double kLoopZero = 4.0;          ///< 0 % of span
inline constexpr double kLoopFull = 20.0;         ///< 100 % of span
inline constexpr double kNe43RangeHigh = 20.5;    ///< at or below: valid measurement
inline constexpr double kNe43FailureHigh = 21.0;  ///< at or above: failure (short, high)
/// Edges are compared within this much, mA (1 nA: far below any ADC's resolution).
inline constexpr double kNe43EdgeTolerance = 1e-6;

/// The band of a loop current I (mA):
///
///   I <= 3.6          kFailureLow     failure signal: fault after the confirmation time
///   3.6 < I < 3.8     kBelowRange     neither measurement nor failure: 0 %, flagged
///   3.8 <= I < 4.0    kSaturatedLow   valid, saturated at 0 %
///   4.0 <= I <= 20.0  kMeasurement    valid, 0..100 % of span
///   20.0 < I <= 20.5  kSaturatedHigh  valid, saturated at 100 %
///   20.5 < I < 21.0   kAboveRange     neither measurement nor failure: 100 %, flagged
///   I >= 21.0         kFailureHigh    failure signal (short circuit, failure high)
///   not finite        kNotANumber     no reading at all (a backend fault, not NE43)
enum class Ne43Band : std::uint8_t {
  kFailureLow,
  kBelowRange,
  kSaturatedLow,
  kMeasurement,
  kSaturatedHigh,
  kAboveRange,
  kFailureHigh,
  kNotANumber,
};

/// Pure: the NE43 band of `ma` (table above).
[[nodiscard]] Ne43Band classify_ne43(double ma) noexcept;

[[nodiscard]] constexpr bool is_failure(Ne43Band b) noexcept {
  return b == Ne43Band::kFailureLow || b == Ne43Band::kFailureHigh;
}
/// The bands NE43 leaves undefined (3.6-3.8 and 20.5-21.0 mA): saturated and flagged.
[[nodiscard]] constexpr bool is_flagged(Ne43Band b) noexcept {
  return b == Ne43Band::kBelowRange || b == Ne43Band::kAboveRange;
}

[[nodiscard]] std::string_view to_string(Ne43Band b) noexcept;

/// What the confirmation timer says about this scan's sample.
enum class Ne43Verdict : std::uint8_t {
  kValid,       ///< not a failure signal
  kConfirming,  ///< a failure signal, not yet confirmed: hold (Quality::kUncertain)
  kFault,       ///< a confirmed failure signal: fault (Quality::kBad)
};

/// NE43 lets a failure signal be confirmed over a time before it is declared.
/// A failure is declared on the first scan at which it has lasted `confirm_s`
/// since the first failing scan, where "lasted" is the larger of the scan
/// clock's elapsed time and (failing scans - 1) x ts. So with scans on time the
/// fault comes exactly ceil(confirm_s / ts) scans after the first failing one
/// (confirm_s = 0: on that scan), and a late scan thread cannot delay it
/// beyond confirm_s plus one scan of wall time. Any non-failing sample restarts
/// the timer. Never allocates; no syscalls.
class Ne43Confirmation {
 public:
  /// confirm_s in [0, 3600] s; ts > 0 the scan period, s.
  Ne43Confirmation(double confirm_s, double ts) noexcept;

  Ne43Verdict step(bool failure, std::int64_t now_ns) noexcept;
  void reset() noexcept { failing_scans_ = 0; }

  /// Failing scans so far in the current failure (0: none).
  [[nodiscard]] std::int64_t failing_scans() const noexcept { return failing_scans_; }
  /// Scans of a failure that are reported kConfirming when scans are on time.
  [[nodiscard]] std::int64_t confirm_scans() const noexcept { return confirm_scans_; }

 private:
  std::int64_t confirm_ns_;
  std::int64_t confirm_scans_;
  std::int64_t failing_scans_ = 0;
  std::int64_t onset_ns_ = 0;
};

}  // namespace stiction::hal::analog
