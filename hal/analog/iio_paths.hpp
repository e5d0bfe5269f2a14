// Where an IIO channel's attributes live: the device folder under the sysfs
// root (by iio:deviceN or by the device's name/label) and the attribute file
// names of the ABI. Start-up only (these allocate and may touch the disk).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "hal/analog/current_scaling.hpp"

namespace stiction::hal::analog {

/// An IIO channel type: in_currentY_* / out_currentY_* (mA) or in_voltageY_*
/// (mV, across a shunt for a current loop).
enum class ChannelKind : std::uint8_t { kCurrent, kVoltage };
enum class Direction : std::uint8_t { kIn, kOut };

[[nodiscard]] constexpr std::string_view to_string(ChannelKind k) noexcept {
  return k == ChannelKind::kCurrent ? "current" : "voltage";
}

/// "in_current0_raw", "out_current1_scale", "in_voltage2_offset" ...
[[nodiscard]] std::string channel_attribute(Direction d, ChannelKind k, int channel,
                                            std::string_view suffix);
/// The attribute shared by every channel of the type: "in_voltage_scale".
[[nodiscard]] std::string shared_attribute(Direction d, ChannelKind k, std::string_view suffix);

/// The folder of `device` under `root`: "iio:deviceN" is taken as is (it must
/// exist); anything else must equal the `name` (or `label`) attribute of
/// exactly one iio:device* folder. False with `error` saying what was found.
bool resolve_iio_device(const std::string& root, const std::string& device, std::string& dir,
                        std::string& error);

/// The channel's scale and offset: the per-channel attribute if present, else
/// the shared one, else the ABI's default (scale 1, offset 0: the raw value is
/// already in mA or mV). False with `error` if a file exists but does not hold
/// a usable number (a scale of 0 included).
bool read_iio_scaling(const std::string& dir, Direction d, ChannelKind k, int channel,
                      IioScaling& scaling, std::string& error);

}  // namespace stiction::hal::analog
