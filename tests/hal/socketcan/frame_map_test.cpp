// Start-up validation of a loop's signals and the frames they form.
#include "hal/socketcan/frame_map.hpp"

#include <gtest/gtest.h>

#include <string>

namespace stiction::hal::can {
namespace {

SignalParams at(std::uint32_t id, std::uint8_t offset, std::uint8_t length, std::uint8_t dlc = 8,
                bool extended = false) {
  SignalParams p;
  p.id = id;
  p.extended = extended;
  p.dlc = dlc;
  p.byte_offset = offset;
  p.length = length;
  return p;
}

FrameMap minimal() {
  FrameMap m;
  m[Role::kPv] = at(0x181, 0, 2);
  m[Role::kOp] = at(0x201, 0, 2);
  return m;
}

std::string keys(const std::vector<MapIssue>& v) {
  std::string s;
  for (const auto& i : v) s += std::string(to_string(i.role)) + "." + i.key + " ";
  return s;
}

TEST(FrameMap, MinimalIsValid) {
  EXPECT_TRUE(minimal().validate().empty());
}

TEST(FrameMap, PvAndOpAreRequired) {
  FrameMap m = minimal();
  m[Role::kPv].reset();
  EXPECT_EQ(keys(m.validate()), "pv.id ");
  m = minimal();
  m[Role::kOp].reset();
  EXPECT_EQ(keys(m.validate()), "op.id ");
}

TEST(FrameMap, SignalIssuesAreReportedPerSignal) {
  FrameMap m = minimal();
  m[Role::kPv]->id = 0x800;        // 11-bit ID too large
  m[Role::kOp] = at(0x201, 6, 4);  // past the 8-byte frame
  EXPECT_EQ(keys(m.validate()), "pv.id op.length ");
}

TEST(FrameMap, SharedFrameWithoutOverlapIsValid) {
  FrameMap m = minimal();
  m[Role::kPosition] = at(0x181, 2, 2);
  m[Role::kState] = at(0x201, 2, 1);
  m[Role::kFlags] = at(0x201, 3, 2);
  EXPECT_TRUE(m.validate().empty()) << keys(m.validate());
  const auto frames = m.frames();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, 0x181u);
  EXPECT_EQ(frames[0].direction, Direction::kIn);
  EXPECT_EQ(frames[0].count, 2);
  EXPECT_EQ(frames[1].id, 0x201u);
  EXPECT_EQ(frames[1].direction, Direction::kOut);
  EXPECT_EQ(frames[1].count, 3);
}

TEST(FrameMap, OverlappingBytesAreRejected) {
  FrameMap m = minimal();
  m[Role::kPosition] = at(0x181, 1, 2);  // byte 1 is the PV's
  EXPECT_EQ(keys(m.validate()), "position.byte_offset ");
  m[Role::kPosition] = at(0x181, 0, 1);
  EXPECT_EQ(keys(m.validate()), "position.byte_offset ");
  m[Role::kPosition] = at(0x181, 2, 6);  // adjacent: fine
  EXPECT_TRUE(m.validate().empty());
}

TEST(FrameMap, AnIdUsedInBothDirectionsIsRejected) {
  FrameMap m = minimal();
  m[Role::kOp] = at(0x181, 4, 2);  // same frame as the PV, other bytes
  EXPECT_EQ(keys(m.validate()), "op.id ");
  m[Role::kOp] = at(0x201, 0, 2);
  m[Role::kState] = at(0x181, 6, 1);
  EXPECT_EQ(keys(m.validate()), "state.id ");
}

TEST(FrameMap, OneIssuePerSignal) {
  FrameMap m = minimal();
  m[Role::kPosition] = at(0x181, 2, 2);
  m[Role::kOp] = at(0x181, 4, 2);  // clashes with both pv and position
  EXPECT_EQ(keys(m.validate()), "op.id ");
}

TEST(FrameMap, DlcMustAgreeWithinAFrame) {
  FrameMap m = minimal();
  m[Role::kPosition] = at(0x181, 2, 2, 4);
  EXPECT_EQ(keys(m.validate()), "position.dlc ");
}

TEST(FrameMap, StandardAndExtendedIdsAreDistinctFrames) {
  FrameMap m = minimal();
  m[Role::kOp] = at(0x181, 0, 2, 8, true);  // 29-bit 0x181 is not 11-bit 0x181
  EXPECT_TRUE(m.validate().empty());
  m[Role::kSp] = at(0x1ABCDE0F, 0, 2, 2, true);
  m[Role::kMode] = at(0x1ABCDE0F, 0, 1, 3, true);
  EXPECT_EQ(keys(m.validate()), "mode.dlc ");
  m[Role::kMode] = at(0x1ABCDE0F, 0, 1, 3, true);
  m[Role::kSp] = at(0x1ABCDE0F, 0, 2, 3, true);
  EXPECT_EQ(keys(m.validate()), "mode.byte_offset ");
  m[Role::kMode] = at(0x1ABCDE0F, 2, 1, 3, true);
  EXPECT_TRUE(m.validate().empty());
  const auto frames = m.frames();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[1].extended);
  EXPECT_EQ(frames[1].id, 0x1ABCDE0Fu);
  EXPECT_EQ(frames[1].count, 2);
}

TEST(FrameMap, RolesHaveDirectionsAndNames) {
  EXPECT_EQ(direction_of(Role::kPv), Direction::kIn);
  EXPECT_EQ(direction_of(Role::kMode), Direction::kIn);
  EXPECT_EQ(direction_of(Role::kOp), Direction::kOut);
  EXPECT_EQ(direction_of(Role::kFlags), Direction::kOut);
  for (Role r : kAllRoles) EXPECT_NE(to_string(r), "?");
}

}  // namespace
}  // namespace stiction::hal::can
