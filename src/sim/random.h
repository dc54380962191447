// Deterministic random numbers for the sensor noise.
//
// std::normal_distribution's algorithm is left to the standard library, so
// its output differs between libraries; jcsweep controls both the generator
// (xoshiro256**, Blackman & Vigna 2018) and the transform (Marsaglia's polar
// method) so that a seed gives the same noise everywhere. Streams are derived
// from a root seed and labels with SplitMix64 mixing, never from execution
// order, so results do not depend on thread count.
//
// Usage:
//   NormalStream noise(DeriveSeed(root_seed, "sensor_errors/acc/white"));
//   double w = noise.Next();        // N(0, 1)
//   double u = noise.NextUniform();  // U[0, 1)
#ifndef JCSWEEP_SIM_RANDOM_H_
#define JCSWEEP_SIM_RANDOM_H_

#include <cstdint>
#include <string_view>

namespace jcsweep::sim {

// SplitMix64 finaliser: a bijective 64-bit mix.
std::uint64_t Mix64(std::uint64_t x);

// FNV-1a, 64 bits: a stable hash of text (identities, stream labels).
std::uint64_t Fnv1a64(std::string_view text);

// A seed for the stream named `label` under `root` (FNV-1a of the label,
// mixed with the root).
std::uint64_t DeriveSeed(std::uint64_t root, std::string_view label);

class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed);

  // Next standard normal deviate.
  double Next();
  // Next uniform deviate in [0, 1) with 53 random bits.
  double NextUniform();

 private:
  std::uint64_t NextBits();

  std::uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_RANDOM_H_
