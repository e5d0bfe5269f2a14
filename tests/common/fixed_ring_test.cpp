#include "common/fixed_ring.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace stiction {
namespace {

TEST(FixedRing, ReadsByAgeNewestFirst) {
  FixedRing<int, 4> r;
  EXPECT_EQ(r.size(), 0u);
  r.push(10);
  r.push(20);
  r.push(30);
  EXPECT_EQ(r.size(), 3u);  // not yet full
  EXPECT_EQ(r.newest(0), 30);
  EXPECT_EQ(r.newest(1), 20);
  EXPECT_EQ(r.newest(2), 10);
}

TEST(FixedRing, AFullRingOverwritesTheOldest) {
  FixedRing<int, 3> r;
  for (int v = 1; v <= 7; ++v) r.push(v);  // holds 5, 6, 7 after wrapping twice
  EXPECT_EQ(r.size(), 3u);                 // full: the capacity
  EXPECT_EQ(r.newest(0), 7);
  EXPECT_EQ(r.newest(1), 6);
  EXPECT_EQ(r.newest(2), 5);
}

TEST(FixedRing, ClearForgetsTheValuesAndStartsAgain) {
  FixedRing<double, 2> r;
  r.push(1.5);
  r.push(2.5);
  r.push(3.5);
  r.clear();
  EXPECT_EQ(r.size(), 0u);
  r.push(-1.0);
  EXPECT_EQ(r.size(), 1u);
  EXPECT_EQ(r.newest(0), -1.0);
  r.push(-2.0);
  EXPECT_EQ(r.newest(0), -2.0);
  EXPECT_EQ(r.newest(1), -1.0);
}

TEST(FixedRing, ACapacityOfOneHoldsTheLastValue) {
  FixedRing<int, 1> r;
  r.push(4);
  r.push(5);
  EXPECT_EQ(r.size(), 1u);
  EXPECT_EQ(r.newest(0), 5);
}

// All its memory is in the object (no pointer to the heap), and copying it
// cannot throw: checked when this file compiles.
static_assert(sizeof(FixedRing<double, 4096>) >= 4096 * sizeof(double));
static_assert(sizeof(FixedRing<double, 4096>) <= 4096 * sizeof(double) + 2 * sizeof(std::size_t));
static_assert(std::is_nothrow_copy_constructible_v<FixedRing<double, 8>>);

}  // namespace
}  // namespace stiction
