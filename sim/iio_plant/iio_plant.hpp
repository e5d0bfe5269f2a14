// The simulated plant (sim/plant.hpp) behind a fake IIO tree: it reads the
// OP current the controller wrote to out_currentY_raw, advances the valve and
// process, and writes the transmitter's PV current to in_currentY_raw, so a
// controller runs closed loop through real files. Fault injection replaces
// the transmitter current (a wire break: 2.0 mA) over plant-time windows.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/numeric.hpp"
#include "hal/analog/sysfs_channel.hpp"
#include "sim/iio_plant/fake_iio_tree.hpp"
#include "sim/plant.hpp"

namespace stiction::sim {

/// The transmitter current forced over [start, start + duration) of plant time.
struct CurrentFault {
  double start = 0.0;     ///< plant time, s
  double duration = 0.0;  ///< s; > 0
  double ma = 2.0;        ///< the loop current meanwhile (2.0: a wire break), mA
};

struct IioPlantParams {
  PlantParams plant;       ///< valve, process, noise (sim/plant.hpp)
  FakeIioTreeParams tree;  ///< where the files are and how they scale
  double period = 0.01;    ///< plant time per exchange, s; a whole multiple of plant.step
  /// The simulated transmitter saturates as NE43 allows a healthy one to: PV
  /// % -> 4 + 16 PV/100 mA, clamped to [3.8, 20.5] mA.
  double transmitter_low_ma = 3.8;
  double transmitter_high_ma = 20.5;
  std::vector<CurrentFault> faults;
};

/// What one exchange saw and did.
struct IioPlantSample {
  double t = 0.0;      ///< plant time after the step, s
  double op_ma = 0.0;  ///< OP current read (the last good one if the read failed), mA
  double op = 0.0;     ///< OP applied to the valve, %
  double stem = 0.0;   ///< valve stem, %
  double pv = 0.0;     ///< measured PV (noise included), %
  double pv_ma = 0.0;  ///< current written to the input (after any fault), mA
  bool fault = false;  ///< a CurrentFault was active
  bool op_read_ok = true;
};

/// open() once (may allocate, throws std::runtime_error with the path), then
/// step() per exchange: never allocates; one pread and one pwrite.
class IioPlant {
 public:
  /// Precondition: !params.plant.validate(params.period).
  explicit IioPlant(const IioPlantParams& params);

  void open();
  /// Read OP, advance by `duration` s (default: the period), measure, write PV.
  IioPlantSample step() noexcept { return step(p_.period); }
  IioPlantSample step(double duration) noexcept;

  /// Force the transmitter current (NaN: back to the plant's own PV), on top
  /// of the scheduled faults; for tests that inject faults by scan.
  void force_current(double ma) noexcept { forced_ma_ = ma; }

  /// Add one fault window at run time, judged as the scheduled ones are (a
  /// new one replaces the last); for a fault started by a signal.
  void add_fault(const CurrentFault& fault) noexcept { added_fault_ = fault; }

  [[nodiscard]] const Plant& plant() const noexcept { return plant_; }
  [[nodiscard]] Plant& plant() noexcept { return plant_; }
  [[nodiscard]] const FakeIioTree& tree() const noexcept { return tree_; }
  [[nodiscard]] std::uint64_t op_read_errors() const noexcept { return op_read_errors_; }

 private:
  [[nodiscard]] double fault_current(double t) const noexcept;

  IioPlantParams p_;
  Plant plant_;
  FakeIioTree tree_;
  hal::analog::SysfsAttribute in_, out_;
  double op_ma_ = 4.0;
  double forced_ma_ = kNaN;
  std::optional<CurrentFault> added_fault_;
  std::uint64_t op_read_errors_ = 0;
};

}  // namespace stiction::sim
