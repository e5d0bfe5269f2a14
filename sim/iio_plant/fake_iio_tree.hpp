// A fake IIO sysfs tree in an ordinary folder: one iio:deviceN folder with a
// `name`, a 4-20 mA input channel (in_currentY_raw/_scale/_offset, or
// in_voltageY_* for a shunt) and a current output (out_currentY_raw/_scale/
// _offset), laid out as the Linux IIO ABI lays out a real ADC/DAC.
#pragma once

#include <string>

#include "hal/analog/current_scaling.hpp"
#include "hal/analog/iio_paths.hpp"

namespace stiction::sim {

/// Width of the raw records the fake tree's writers use (right-aligned,
/// blanks first, then '\n'): every write is one pwrite of the same size.
inline constexpr int kFakeRecordWidth = 12;

struct FakeIioTreeParams {
  std::string root;                        ///< folder to create the device folder in (created)
  int device_index = 0;                    ///< N of iio:deviceN; [0, 999]
  std::string name = "stiction-fake-iio";  ///< the device's `name` attribute
  /// The PV input: kind, channel, IIO scale/offset (scale in mA or mV per LSB).
  hal::analog::ChannelKind input_kind = hal::analog::ChannelKind::kCurrent;
  int input_channel = 0;
  hal::analog::IioScaling input_scaling{0.001, 0.0};  ///< 1 uA (or 1 uV) per LSB
  double shunt_ohms = 250.0;                          ///< input_kind = voltage
  /// The OP output.
  int output_channel = 0;
  hal::analog::IioScaling output_scaling{0.001, 0.0};  ///< 1 uA per LSB
  bool shared_scale = false;  ///< write in_current_scale instead of in_current0_scale ...
};

/// The device folder and its attribute paths, once created.
struct FakeIioTree {
  std::string device_dir;  ///< root/iio:deviceN
  std::string input_raw;   ///< .../in_current0_raw (or in_voltage0_raw)
  std::string output_raw;  ///< .../out_current0_raw
  FakeIioTreeParams params;
};

/// Create (or refresh) the tree: every attribute written, the input holding
/// `input_ma` and the output `output_ma`. Throws std::runtime_error naming
/// the path on failure.
FakeIioTree create_fake_iio_tree(const FakeIioTreeParams& params, double input_ma = 4.0,
                                 double output_ma = 4.0);

/// The paths of an existing tree laid out by `params` (nothing is written).
FakeIioTree fake_iio_tree_paths(const FakeIioTreeParams& params);

/// The raw code a fake channel holds for a loop current, rounded.
[[nodiscard]] long long input_raw_for(const FakeIioTreeParams& p, double ma) noexcept;
[[nodiscard]] long long output_raw_for(const FakeIioTreeParams& p, double ma) noexcept;
/// The loop current of an output raw code.
[[nodiscard]] double output_ma_for(const FakeIioTreeParams& p, double raw) noexcept;

}  // namespace stiction::sim
