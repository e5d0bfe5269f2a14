// Classification of SocketCAN error frames (CAN_ERR_FLAG set; linux/can/error.h).
#pragma once

#include <linux/can.h>
#include <cstdint>

namespace stiction::hal::can {

/// What one error frame says, reduced to what the loop acts on.
struct ErrorClass {
  bool bus_off = false;        ///< CAN_ERR_BUSOFF: the controller left the bus
  bool error_passive = false;  ///< CAN_ERR_CRTL_{RX,TX}_PASSIVE
  bool warning = false;        ///< CAN_ERR_CRTL_{RX,TX}_WARNING (counted only)
  bool active = false;         ///< CAN_ERR_CRTL_ACTIVE: back to error-active
  bool restarted = false;      ///< CAN_ERR_RESTARTED: the controller restarted after bus-off
  bool overflow = false;       ///< CAN_ERR_CRTL_{RX,TX}_OVERFLOW: controller buffer overflow
  bool protocol = false;       ///< CAN_ERR_PROT / CAN_ERR_BUSERROR / CAN_ERR_ACK / LOSTARB / TRX
  bool tx_timeout = false;     ///< CAN_ERR_TX_TIMEOUT

  /// The loop must not trust the bus: bus-off or error-passive.
  [[nodiscard]] bool fault() const noexcept { return bus_off || error_passive; }
  /// The bus is usable again.
  [[nodiscard]] bool recovered() const noexcept { return active || restarted; }
};

/// Precondition: f.can_id & CAN_ERR_FLAG. Pure.
[[nodiscard]] ErrorClass classify_error(const can_frame& f) noexcept;

/// The error classes the backend subscribes to (CAN_RAW_ERR_FILTER): all of them.
inline constexpr can_err_mask_t kErrorMask = CAN_ERR_MASK;

}  // namespace stiction::hal::can
