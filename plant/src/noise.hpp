#pragma once
// Deterministic Gaussian noise: splitmix64 and Box-Muller. The generator state is part of
// PlantState, so a snapshot/restore replays the same noise.
#include <cmath>
#include <cstdint>

namespace dct::plant {

inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Standard normal sample.
inline double Gaussian(std::uint64_t& state) {
  constexpr double kTwoPi = 6.283185307179586;
  constexpr double kScale = 1.0 / 9007199254740992.0;                               // 2^-53
  const double u1 = (static_cast<double>(SplitMix64(state) >> 11) + 1.0) * kScale;  // (0, 1]
  const double u2 = static_cast<double>(SplitMix64(state) >> 11) * kScale;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace dct::plant
