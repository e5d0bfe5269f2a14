// raw <-> mA (IIO scale/offset), shunt voltage, zero/span trim, mA <-> %.
#include "hal/analog/current_scaling.hpp"

#include <gtest/gtest.h>

namespace stiction::hal::analog {
namespace {

TEST(CurrentScaling, FourToTwentyIsZeroToHundred) {
  EXPECT_DOUBLE_EQ(ma_to_percent(4.0), 0.0);
  EXPECT_DOUBLE_EQ(ma_to_percent(8.0), 25.0);
  EXPECT_DOUBLE_EQ(ma_to_percent(12.0), 50.0);
  EXPECT_DOUBLE_EQ(ma_to_percent(20.0), 100.0);
  EXPECT_NEAR(ma_to_percent(3.8), -1.25, 1e-12);  // not clamped here
  EXPECT_NEAR(ma_to_percent(20.5), 103.125, 1e-12);
  for (double pct : {0.0, 12.5, 50.0, 99.0, 100.0})
    EXPECT_NEAR(ma_to_percent(percent_to_ma(pct)), pct, 1e-12);
  EXPECT_DOUBLE_EQ(percent_to_ma(75.0), 16.0);
}

TEST(CurrentScaling, IioOffsetIsAddedBeforeScaling) {
  const IioScaling s{0.5, -100.0};  // (raw - 100) * 0.5
  EXPECT_DOUBLE_EQ(raw_to_value(s, 124.0), 12.0);
  EXPECT_DOUBLE_EQ(value_to_raw(s, 12.0), 124.0);
  const IioScaling identity{};  // no _scale, no _offset: raw is already in mA
  EXPECT_DOUBLE_EQ(raw_to_value(identity, 7.25), 7.25);
  // A 16-bit converter spanning 0-24 mA.
  const IioScaling dac{24.0 / 65535.0, 0.0};
  EXPECT_NEAR(raw_to_value(dac, 43690.0), 16.0, 1e-3);
}

TEST(CurrentScaling, ShuntVoltageToCurrent) {
  EXPECT_DOUBLE_EQ(shunt_mv_to_ma(1000.0, 250.0), 4.0);  // 1 V across 250 ohm
  EXPECT_DOUBLE_EQ(shunt_mv_to_ma(5000.0, 250.0), 20.0);
  EXPECT_DOUBLE_EQ(shunt_mv_to_ma(2400.0, 120.0), 20.0);
  EXPECT_DOUBLE_EQ(shunt_ma_to_mv(12.0, 250.0), 3000.0);
}

TEST(CurrentScaling, NoTrimIsTheIdentity) {
  const Calibration none{};
  for (double ma : {0.0, 3.6, 4.0, 12.0, 20.0, 22.0}) {
    EXPECT_DOUBLE_EQ(device_to_loop(none, ma), ma);
    EXPECT_DOUBLE_EQ(loop_to_device(none, ma), ma);
  }
}

TEST(CurrentScaling, TrimsMapTheReadingsOntoFourAndTwenty) {
  // A calibrator injects 4.000 and 20.000 mA; the channel reads 4.012 and 19.950.
  const Calibration c{0.012, -0.05};
  EXPECT_NEAR(device_to_loop(c, 4.012), 4.0, 1e-12);
  EXPECT_NEAR(device_to_loop(c, 19.95), 20.0, 1e-12);
  EXPECT_NEAR(device_to_loop(c, (4.012 + 19.95) / 2), 12.0, 1e-12);  // straight line
  for (double ma : {2.0, 3.6, 4.0, 11.0, 20.0, 21.0})
    EXPECT_NEAR(loop_to_device(c, device_to_loop(c, ma)), ma, 1e-12);
  // An output: to put 4 mA on the loop the device is told 4 + zero_trim.
  EXPECT_NEAR(loop_to_device(c, 4.0), 4.012, 1e-12);
  EXPECT_NEAR(loop_to_device(c, 20.0), 19.95, 1e-12);
}

}  // namespace
}  // namespace stiction::hal::analog
