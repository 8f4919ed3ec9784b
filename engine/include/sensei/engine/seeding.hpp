#pragma once
/// \file
/// \brief Seed derivation shared by every module: splitmix64 (Steele, Lea and Flood, "Fast
/// splittable pseudorandom number generators", 2014), which turns any 64-bit value into a
/// well-mixed one. Streams derived from one run seed this way (per demonstration, question,
/// trial...) do not depend on thread count or on the order in which they are drawn.

#include <cstdint>

namespace sensei::engine {

/// The golden-ratio increment of splitmix64's state.
inline constexpr std::uint64_t kSplitmixIncrement = 0x9e3779b97f4a7c15ull;

/// splitmix64's output for the state `x` (the state is advanced by the increment first), a
/// bijection of the 64-bit values.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += kSplitmixIncrement;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace sensei::engine
