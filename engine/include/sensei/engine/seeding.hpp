#pragma once
/// \file
/// \brief Seed derivation shared by every module: splitmix64 (Steele, Lea and Flood, "Fast
/// splittable pseudorandom number generators", 2014), which turns any 64-bit value into a
/// well-mixed one. Streams derived from one run seed this way (per demonstration, question,
/// trial...) do not depend on thread count or on the order in which they are drawn.

#include <cstdint>
#include <random>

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

/// A uniform draw in [0, 1) from the generator's top 53 bits: the same on every standard library
/// (std::uniform_real_distribution's output is not specified).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace sensei::engine
