// Sparkplug B edge-node logic: topics, seq and bdSeq wrap, aliases, what the
// births and the data messages carry, and the decoding of commands.
#include "telemetry/sparkplug.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

namespace stiction::telemetry::sparkplug {
namespace {

LoopView view(double pv) {
  LoopView v;
  v.scan = 10;
  v.sp = 50;
  v.pv = pv;
  v.op = 42;
  v.stem = 41.5;
  v.mode = control::Mode::kProposedKnocker;
  v.state = control::LoopState::kHold;
  v.iae = 0.25;
  v.vr = 7;
  v.travel = 123.5;
  v.pulses = 80;
  v.hold_time = 30.5;
  v.faults = 2;
  return v;
}

const Payload::Metric* find(const Payload& p, std::string_view name) {
  for (const auto& m : p.metrics())
    if (m.name() == name) return &m;
  return nullptr;
}

TEST(SparkplugTopic, RoundTripsAndRejectsOthers) {
  EXPECT_EQ(topic("g", MessageType::kNBirth, "box"), "spBv1.0/g/NBIRTH/box");
  EXPECT_EQ(topic("g", MessageType::kDData, "box", "fv101"), "spBv1.0/g/DDATA/box/fv101");
  const auto t = parse_topic("spBv1.0/g/DCMD/box/fv101");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, MessageType::kDCmd);
  EXPECT_EQ(t->group, "g");
  EXPECT_EQ(t->node, "box");
  EXPECT_EQ(t->device, "fv101");
  const auto n = parse_topic("spBv1.0/g/NCMD/box");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->type, MessageType::kNCmd);
  EXPECT_TRUE(n->device.empty());
  EXPECT_FALSE(parse_topic("spBv1.0/g/DCMD/box"));        // a device type needs a device
  EXPECT_FALSE(parse_topic("spBv1.0/g/NCMD/box/fv101"));  // a node type has none
  EXPECT_FALSE(parse_topic("spAv1.0/g/NCMD/box"));        // another namespace
  EXPECT_FALSE(parse_topic("spBv1.0/g/XCMD/box"));        // no such type
  EXPECT_FALSE(parse_topic("spBv1.0//NCMD/box"));         // empty element
  EXPECT_FALSE(parse_topic("spBv1.0/g/DDATA/box/a/b"));   // too deep
}

TEST(SparkplugSequence, CountsZeroTo255ThenWraps) {
  Sequence s;
  for (std::uint64_t k = 0; k < 256; ++k) EXPECT_EQ(s.take(), k);
  EXPECT_EQ(s.take(), 0u);
  EXPECT_EQ(s.take(), 1u);
  s.reset();
  EXPECT_EQ(s.take(), 0u);
}

TEST(SparkplugBdSeq, FirstSessionIsZeroThenOneMoreEachWrapping) {
  BdSeq b;
  EXPECT_FALSE(b.started());
  EXPECT_EQ(b.next_session(), 0u);
  EXPECT_EQ(b.next_session(), 1u);
  for (int k = 2; k < 256; ++k) EXPECT_EQ(b.next_session(), static_cast<std::uint64_t>(k));
  EXPECT_EQ(b.next_session(), 0u);
}

TEST(SparkplugAlias, UniqueAcrossNodeAndDevices) {
  std::vector<std::uint64_t> seen;
  for (std::size_t k = 0; k < kNodeMetrics.size() + 2; ++k) seen.push_back(node_alias(k));
  for (std::size_t d = 0; d < 16; ++d)
    for (std::size_t k = 0; k < kLoopMetrics.size(); ++k) seen.push_back(device_alias(d, k));
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  EXPECT_EQ(device_alias(0, 0), 1001u);
  EXPECT_EQ(device_alias(2, 3), 3004u);
}

TEST(SparkplugEdgeNode, SessionWillBirthsAndSequence) {
  EdgeNode node(2);
  const Payload will = node.begin_session(1000);
  EXPECT_FALSE(will.has_seq());  // NDEATH has no seq
  ASSERT_EQ(will.metrics_size(), 1);
  EXPECT_EQ(will.metrics(0).name(), "bdSeq");
  EXPECT_EQ(will.metrics(0).datatype(), 4u);  // Int64
  EXPECT_EQ(will.metrics(0).long_value(), 0u);

  EngineView e;
  e.scans = 123;
  e.overruns = 1;
  const NodeMetrics nm = node_metrics(e, LinkCounters{});
  const Payload nb = node.node_birth(nm, 2000);
  EXPECT_EQ(nb.seq(), 0u);
  EXPECT_EQ(nb.timestamp(), 2000u);
  ASSERT_EQ(nb.metrics_size(), static_cast<int>(kNodeMetrics.size() + 2));
  EXPECT_EQ(nb.metrics(0).name(), "bdSeq");
  EXPECT_EQ(nb.metrics(0).long_value(), 0u);  // the Will's
  EXPECT_EQ(nb.metrics(1).name(), "Node Control/Rebirth");
  EXPECT_EQ(nb.metrics(1).datatype(), 11u);
  EXPECT_FALSE(nb.metrics(1).boolean_value());
  for (const auto& m : nb.metrics()) {
    EXPECT_TRUE(m.has_name() && m.has_alias() && m.has_timestamp() && m.has_datatype()) << m.name();
  }
  EXPECT_EQ(find(nb, "Scan/Count")->long_value(), 123u);
  EXPECT_EQ(find(nb, "Scan/Overruns")->long_value(), 1u);

  const LoopMetrics lm = loop_metrics(view(49.8), CommandEcho{});
  const Payload db = node.device_birth(1, lm, 2000);
  EXPECT_EQ(db.seq(), 1u);
  ASSERT_EQ(db.metrics_size(), static_cast<int>(kLoopMetrics.size()));
  for (int k = 0; k < db.metrics_size(); ++k) {
    EXPECT_EQ(db.metrics(k).name(), kLoopMetrics[static_cast<std::size_t>(k)].name);
    EXPECT_EQ(db.metrics(k).alias(), device_alias(1, static_cast<std::size_t>(k)));
  }
  EXPECT_EQ(find(db, "Mode")->string_value(), "proposed+knocker");
  EXPECT_EQ(find(db, "State")->string_value(), "HOLD");
  EXPECT_DOUBLE_EQ(find(db, "SP")->double_value(), 50);
  EXPECT_DOUBLE_EQ(find(db, "PV")->double_value(), 49.8);
  EXPECT_DOUBLE_EQ(find(db, "Stem")->double_value(), 41.5);
  EXPECT_EQ(find(db, "VR")->long_value(), 7u);
  EXPECT_EQ(find(db, "Pulses")->long_value(), 80u);
  EXPECT_DOUBLE_EQ(find(db, "HOLD time")->double_value(), 30.5);
  EXPECT_EQ(find(db, "Faults")->long_value(), 2u);

  // Nothing changed: no DDATA, and no seq used.
  EXPECT_FALSE(node.device_data(1, lm, 2100));
  EXPECT_EQ(node.next_seq(), 2u);
  // PV changed: a DDATA with PV alone, by alias.
  const auto dd = node.device_data(1, loop_metrics(view(49.9), CommandEcho{}), 2200);
  ASSERT_TRUE(dd);
  EXPECT_EQ(dd->seq(), 2u);
  ASSERT_EQ(dd->metrics_size(), 1);
  EXPECT_FALSE(dd->metrics(0).has_name());
  EXPECT_EQ(dd->metrics(0).alias(), device_alias(1, 3));  // PV
  EXPECT_DOUBLE_EQ(dd->metrics(0).double_value(), 49.9);
  EXPECT_EQ(dd->metrics(0).timestamp(), 2200u);

  // A rebirth restarts seq at 0 and keeps the bdSeq; a new session advances it.
  EXPECT_EQ(node.node_birth(nm, 3000).seq(), 0u);
  EXPECT_EQ(node.bd_seq(), 0u);
  const Payload will2 = node.begin_session(4000);
  EXPECT_EQ(will2.metrics(0).long_value(), 1u);
  EXPECT_EQ(node.node_birth(nm, 4000).metrics(0).long_value(), 1u);
}

TEST(SparkplugEdgeNode, SeqIsSharedByNodeAndDevicesAndWraps) {
  EdgeNode node(1);
  (void)node.begin_session(0);
  const NodeMetrics nm = node_metrics(EngineView{}, LinkCounters{});
  (void)node.node_birth(nm, 0);
  (void)node.device_birth(0, loop_metrics(view(0), CommandEcho{}), 0);
  std::uint64_t expected = 2;
  for (int k = 1; k < 300; ++k) {
    const auto d = node.device_data(0, loop_metrics(view(k), CommandEcho{}), 0);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->seq(), expected % 256);
    ++expected;
  }
}

TEST(SparkplugEdgeNode, NonFiniteValueIsAnExplicitNull) {
  EdgeNode node(1);
  const Payload db = node.device_birth(
      0, loop_metrics(view(std::numeric_limits<double>::quiet_NaN()), CommandEcho{}), 0);
  const Payload::Metric* pv = find(db, "PV");
  ASSERT_NE(pv, nullptr);
  EXPECT_TRUE(pv->is_null());
  EXPECT_EQ(pv->value_case(), Payload::Metric::VALUE_NOT_SET);
  EXPECT_EQ(pv->datatype(), 10u);
}

TEST(SparkplugCommand, DecodesByNameAndByAlias) {
  Payload p;
  auto* a = p.add_metrics();
  a->set_name("SP");
  set_value(*a, DataType::kDouble, 61.5);
  auto* b = p.add_metrics();
  b->set_alias(device_alias(3, 0));  // Mode of device 3
  set_value(*b, DataType::kString, std::string("pi"));
  auto* c = p.add_metrics();
  c->set_name("VR");
  c->set_datatype(4);
  c->set_long_value(static_cast<std::uint64_t>(-5));  // Int64 two's complement
  const auto w = decode_command(p.SerializeAsString(), 3);
  ASSERT_TRUE(w);
  ASSERT_EQ(w->size(), 3u);
  EXPECT_EQ((*w)[0].name, "SP");
  EXPECT_EQ((*w)[0].json_value, "61.5");
  EXPECT_EQ((*w)[1].name, "Mode");
  EXPECT_EQ((*w)[1].json_value, "\"pi\"");
  EXPECT_EQ((*w)[2].json_value, "-5");

  Payload r;
  auto* rb = r.add_metrics();
  rb->set_alias(2);  // Node Control/Rebirth by alias
  set_value(*rb, DataType::kBoolean, true);
  const auto n = decode_command(r.SerializeAsString(), kNode);
  ASSERT_TRUE(n);
  EXPECT_EQ((*n)[0].name, kRebirthName);
  EXPECT_EQ((*n)[0].json_value, "true");

  EXPECT_FALSE(decode_command(std::string("\xff\xff\xff", 3), 0));
}

}  // namespace
}  // namespace stiction::telemetry::sparkplug
