#include "sensei/engine/seeding.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>

namespace sensei::engine {
namespace {

// The reference splitmix64 stream from state 0 (Vigna's splitmix64.c): its first outputs.
TEST(Splitmix64, MatchesTheReferenceStream) {
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafull);
  EXPECT_EQ(splitmix64(kSplitmixIncrement), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(splitmix64(2 * kSplitmixIncrement), 0x06c45d188009454full);
}

TEST(Splitmix64, NeighbouringInputsGiveDistinctOutputs) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t x = 0; x < 10000; ++x) seen.insert(splitmix64(x));
  EXPECT_EQ(seen.size(), 10000u);
}

}  // namespace
}  // namespace sensei::engine
