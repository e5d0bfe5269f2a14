// The sysfs plant: it reads the OP current the controller wrote, drives the
// plant with it and writes the transmitter current, faults included.
#include "sim/iio_plant/iio_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/numeric.hpp"
#include "hal/analog/sysfs_channel.hpp"
#include "support/allocation_counter.hpp"
#include "support/subprocess.hpp"

namespace stiction::sim {
namespace {

double first_value(const std::string& path) {
  const std::string text = test::read_file(path);
  double v = kNaN;
  EXPECT_EQ(hal::analog::parse_attribute(text.data(), text.size(), v), hal::analog::AttrResult::kOk)
      << text;
  return v;
}

struct PlantRig {
  explicit PlantRig(FakeIioTreeParams tree = {}) {
    tree.root = test::temp_dir("iio-plant");
    params.tree = tree;
    params.plant.noise.sigma = 0.0;
    params.faults = {CurrentFault{1.0, 0.5, 2.0}, CurrentFault{3.0, 0.2, 22.0}};
    t = create_fake_iio_tree(tree);
    plant.emplace(params);
    plant->open();
  }
  void set_op_ma(double ma) const {
    test::write_file(t.output_raw, std::to_string(output_raw_for(params.tree, ma)) + "\n");
  }
  double pv_ma() const {
    const double raw = first_value(t.input_raw);
    const double value = hal::analog::raw_to_value(params.tree.input_scaling, raw);
    return params.tree.input_kind == hal::analog::ChannelKind::kVoltage
               ? hal::analog::shunt_mv_to_ma(value, params.tree.shunt_ohms)
               : value;
  }
  IioPlantParams params;
  FakeIioTree t;
  std::optional<IioPlant> plant;
};

TEST(IioPlant, TheOpCurrentDrivesTheValveAndThePvCurrentFollows) {
  PlantRig rig;
  rig.set_op_ma(20.0);  // OP 100 %
  IioPlantSample s;
  for (int k = 0; k < 90; ++k) s = rig.plant->step();  // 0.9 s
  EXPECT_DOUBLE_EQ(s.op, 100.0);
  EXPECT_GT(s.stem, 50.0);
  EXPECT_GT(s.pv, 10.0);
  EXPECT_NEAR(rig.pv_ma(), 4.0 + 16.0 * s.pv / 100.0, 1e-3);  // 1 uA codes
  EXPECT_FALSE(s.fault);
  EXPECT_EQ(first_value(rig.t.input_raw), std::llround(s.pv_ma * 1000));
  // The record is fixed-size: blanks, digits, a newline.
  EXPECT_EQ(test::read_file(rig.t.input_raw).size(),
            static_cast<std::size_t>(kFakeRecordWidth + 1));
}

TEST(IioPlant, FaultWindowsForceTheCurrent) {
  PlantRig rig;
  rig.set_op_ma(12.0);
  int broken = 0, high = 0;
  for (int k = 0; k < 400; ++k) {
    const IioPlantSample s = rig.plant->step();
    const bool in_break = s.t >= 1.0 - 1e-9 && s.t < 1.5 - 1e-9;
    const bool in_high = s.t >= 3.0 - 1e-9 && s.t < 3.2 - 1e-9;
    ASSERT_EQ(s.fault, in_break || in_high) << s.t;
    if (in_break) {
      ASSERT_EQ(rig.pv_ma(), 2.0);
      ++broken;
    }
    if (in_high) {
      ASSERT_EQ(rig.pv_ma(), 22.0);
      ++high;
    }
    if (!s.fault) {
      ASSERT_TRUE(rig.pv_ma() >= 3.8 && rig.pv_ma() <= 20.5) << rig.pv_ma();
    }
  }
  EXPECT_EQ(broken, 50);  // 0.5 s of 0.01 s exchanges
  EXPECT_EQ(high, 20);
  rig.plant->force_current(2.0);
  (void)rig.plant->step();
  EXPECT_EQ(rig.pv_ma(), 2.0);
  rig.plant->force_current(kNaN);
  (void)rig.plant->step();
  EXPECT_NE(rig.pv_ma(), 2.0);
}

TEST(IioPlant, AnAddedFaultIsAWindowLikeTheScheduledOnes) {
  PlantRig rig;  // its scheduled faults: [1.0, 1.5) and [3.0, 3.2)
  rig.set_op_ma(12.0);
  for (int k = 0; k < 200; ++k) (void)rig.plant->step();  // t = 2.0 s
  rig.plant->add_fault({rig.plant->plant().time() + 0.01, 0.3, 2.0});
  int broken = 0;
  for (int k = 0; k < 90; ++k) {  // to t = 2.9 s
    const IioPlantSample s = rig.plant->step();
    const bool in_break = s.t >= 2.01 - 1e-9 && s.t < 2.31 - 1e-9;
    ASSERT_EQ(s.fault, in_break) << s.t;
    if (in_break) {
      ASSERT_EQ(rig.pv_ma(), 2.0);
      ++broken;
    }
  }
  EXPECT_EQ(broken, 30);  // 0.3 s of 0.01 s exchanges, from the first one after add_fault
}

TEST(IioPlant, TheTransmitterSaturatesAsNe43Allows) {
  PlantRig rig;
  rig.set_op_ma(4.0);
  const IioPlantSample s = rig.plant->step();  // PV 0 %: 4 mA
  EXPECT_EQ(s.pv_ma, 4.0);
  rig.plant->plant().set_load(-50.0);  // drive the process below its range
  for (int k = 0; k < 200; ++k) (void)rig.plant->step();
  EXPECT_NEAR(rig.pv_ma(), 3.8, 1e-12);
}

TEST(IioPlant, AnUnreadableOpKeepsTheLastOne) {
  PlantRig rig;
  rig.set_op_ma(16.0);
  EXPECT_DOUBLE_EQ(rig.plant->step().op, 75.0);
  test::write_file(rig.t.output_raw, "garbage\n");
  const IioPlantSample s = rig.plant->step();
  EXPECT_FALSE(s.op_read_ok);
  EXPECT_DOUBLE_EQ(s.op, 75.0);
  EXPECT_EQ(rig.plant->op_read_errors(), 1u);
}

TEST(IioPlant, AVoltageInputGetsMillivoltCodes) {
  FakeIioTreeParams tree;
  tree.input_kind = hal::analog::ChannelKind::kVoltage;
  tree.input_scaling = {0.125, 0.0};
  tree.shunt_ohms = 150.0;
  PlantRig rig(tree);
  rig.set_op_ma(4.0);
  (void)rig.plant->step();
  EXPECT_EQ(rig.t.input_raw, rig.t.device_dir + "/in_voltage0_raw");
  EXPECT_EQ(first_value(rig.t.input_raw), 4.0 * 150.0 / 0.125);  // 600 mV
}

TEST(IioPlant, StepsNeverAllocate) {
  PlantRig rig;
  rig.set_op_ma(12.0);
  const test::AllocationScope scope;
  for (int k = 0; k < 2000; ++k) (void)rig.plant->step();
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
}  // namespace stiction::sim
