// Configuration of the `socketcan` backend: [loop.NAME.can] (interface,
// timeouts) and one block per mapped value, [loop.NAME.can_pv], .can_position,
// .can_sp, .can_mode (inputs) and .can_op, .can_state, .can_flags (outputs),
// all with the same keys (id, extended, dlc, byte_offset, length, byte_order,
// signed, scale, offset, min, max). can_pv and can_op are required; a value
// whose block is absent is not used.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "daemon/backend_config.hpp"
#include "hal/socketcan/socketcan_backend.hpp"

namespace stiction::daemon {

/// One value's keys, as the config spells them (bound to hal::can::SignalParams by check()).
struct CanSignalSpec {
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;
  int byte_offset = 0;
  int length = 2;
  hal::can::ByteOrder byte_order = hal::can::ByteOrder::kLittle;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  double min = -1e15;
  double max = 1e15;

  [[nodiscard]] hal::can::SignalParams params() const noexcept;
};

/// [loop.NAME.can]
struct CanBusSpec {
  std::string interface = "can0";
  double pv_timeout = 0.5;
  int rx_budget = 256;
  int receive_buffer = 0;
  bool error_passive_fault = true;
};

/// The section block name of a value's role: "can_pv", "can_op", ...
[[nodiscard]] std::string_view can_block_name(hal::can::Role role) noexcept;

class SocketcanBackendConfig final : public BackendConfig {
 public:
  SocketcanBackendConfig();

  std::vector<std::string_view> blocks() const override;
  void apply(std::string_view block, const config::IniFile& file, const config::IniSection& section,
             config::ConfigErrors& errors) override;
  void check(double period, const config::IniFile& file, const std::string& prefix,
             config::ConfigErrors& errors) override;
  void print(const std::string& prefix, std::ostream& out) const override;
  std::unique_ptr<hal::Backend> create(double period) const override;
  std::unique_ptr<BackendConfig> clone() const override;

  /// The backend's parameters (after check() passed): the daemon builds its
  /// backend from them, stiction-plant its side of the same bus.
  [[nodiscard]] const hal::SocketcanParams& params() const { return *params_; }

 private:
  CanBusSpec bus_;
  std::array<CanSignalSpec, hal::can::kRoleCount> signals_{};
  std::array<bool, hal::can::kRoleCount> present_{};
  std::optional<hal::SocketcanParams> params_;
};

[[nodiscard]] BackendKind socketcan_backend_kind();

}  // namespace stiction::daemon
