// The JSON topic tree: the object every round, the leaves when they change.
#include "telemetry/json_tree.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <nlohmann/json.hpp>

namespace stiction::telemetry {
namespace {

TEST(JsonTree, ObjectEveryRoundLeavesOnChange) {
  JsonTree tree("stiction/box1", {"fv101", "fv102"});
  LoopView v;
  v.scan = 3;
  v.t = 0.3;
  v.sp = 50;
  v.pv = 49.5;
  v.state = control::LoopState::kHold;
  auto first = tree.loop(1, v, CommandEcho{});
  ASSERT_EQ(first.size(), kLoopMetrics.size() + 1);  // every leaf, then the object
  EXPECT_EQ(first[0].topic, "stiction/box1/loops/fv102/mode");
  EXPECT_EQ(first[0].payload, "\"pi\"");
  EXPECT_EQ(first[3].topic, "stiction/box1/loops/fv102/pv");
  EXPECT_EQ(first[3].payload, "49.5");
  EXPECT_EQ(first.back().topic, "stiction/box1/loops/fv102");
  const auto object = nlohmann::json::parse(first.back().payload);
  EXPECT_EQ(object["name"], "fv102");
  EXPECT_EQ(object["scan"], 3);
  EXPECT_EQ(object["state"], "HOLD");
  EXPECT_EQ(object["sp"], 50.0);
  EXPECT_EQ(object["hold_time_s"], 0.0);

  v.pv = 49.6;
  const auto second = tree.loop(1, v, CommandEcho{});
  ASSERT_EQ(second.size(), 2u);  // PV, and the object
  EXPECT_EQ(second[0].topic, "stiction/box1/loops/fv102/pv");
  EXPECT_EQ(second[0].payload, "49.6");
  v.pv = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(tree.loop(1, v, CommandEcho{})[0].payload, "null");
  tree.reset();
  EXPECT_EQ(tree.loop(1, v, CommandEcho{}).size(), kLoopMetrics.size() + 1);

  EngineView e;
  e.scans = 10;
  e.running = true;
  LinkCounters c;
  c.bd_seq = 4;
  c.dropped = 2;
  const JsonMessage d = tree.daemon("box1", e, c);
  EXPECT_EQ(d.topic, "stiction/box1/daemon");
  const auto dj = nlohmann::json::parse(d.payload);
  EXPECT_EQ(dj["bd_seq"], 4);
  EXPECT_EQ(dj["scans"], 10);
  EXPECT_EQ(dj["mqtt_dropped"], 2);
  EXPECT_EQ(dj["running"], true);
  EXPECT_EQ(tree.cmd_topic(), "stiction/box1/cmd");
}

}  // namespace
}  // namespace stiction::telemetry
