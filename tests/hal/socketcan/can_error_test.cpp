// Classification of CAN error frames (linux/can/error.h).
#include "hal/socketcan/can_error.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace stiction::hal::can {
namespace {

can_frame err(canid_t classes, std::uint8_t crtl = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = crtl;
  return f;
}

TEST(CanError, BusOffIsAFault) {
  const ErrorClass c = classify_error(err(CAN_ERR_BUSOFF));
  EXPECT_TRUE(c.bus_off);
  EXPECT_TRUE(c.fault());
  EXPECT_FALSE(c.recovered());
}

TEST(CanError, ErrorPassiveIsAFaultWarningIsNot) {
  EXPECT_TRUE(classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)).fault());
  EXPECT_TRUE(classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)).error_passive);
  const ErrorClass w = classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_TRUE(w.warning);
  EXPECT_FALSE(w.fault());
  // data[1] means nothing without CAN_ERR_CRTL
  EXPECT_FALSE(classify_error(err(CAN_ERR_PROT, CAN_ERR_CRTL_RX_PASSIVE)).fault());
}

TEST(CanError, RecoveryFrames) {
  EXPECT_TRUE(classify_error(err(CAN_ERR_RESTARTED)).recovered());
  EXPECT_TRUE(classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)).recovered());
  EXPECT_FALSE(classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)).fault());
}

TEST(CanError, OtherClassesAreCountedOnly) {
  for (canid_t c : {CAN_ERR_PROT, CAN_ERR_BUSERROR, CAN_ERR_ACK, CAN_ERR_LOSTARB, CAN_ERR_TRX}) {
    const ErrorClass e = classify_error(err(c));
    EXPECT_TRUE(e.protocol) << c;
    EXPECT_FALSE(e.fault()) << c;
  }
  EXPECT_TRUE(classify_error(err(CAN_ERR_TX_TIMEOUT)).tx_timeout);
  EXPECT_TRUE(classify_error(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)).overflow);
  can_frame short_frame = err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  short_frame.len = 1;  // data[1] not there
  EXPECT_FALSE(classify_error(short_frame).fault());
}

}  // namespace
}  // namespace stiction::hal::can
