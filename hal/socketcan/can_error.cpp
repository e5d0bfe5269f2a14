#include "hal/socketcan/can_error.hpp"

#include <linux/can/error.h>

namespace stiction::hal::can {

ErrorClass classify_error(const can_frame& f) noexcept {
  ErrorClass c;
  const canid_t e = f.can_id & CAN_ERR_MASK;
  // data[1] is only meaningful with CAN_ERR_CRTL and a frame long enough.
  const std::uint8_t crtl = (e & CAN_ERR_CRTL) != 0 && f.len > 1 ? f.data[1] : 0;
  c.bus_off = (e & CAN_ERR_BUSOFF) != 0;
  c.restarted = (e & CAN_ERR_RESTARTED) != 0;
  c.tx_timeout = (e & CAN_ERR_TX_TIMEOUT) != 0;
  c.protocol =
      (e & (CAN_ERR_PROT | CAN_ERR_BUSERROR | CAN_ERR_ACK | CAN_ERR_LOSTARB | CAN_ERR_TRX)) != 0;
  c.error_passive = (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
  c.warning = (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
  c.overflow = (crtl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
  c.active = (crtl & CAN_ERR_CRTL_ACTIVE) != 0;
  return c;
}

}  // namespace stiction::hal::can
