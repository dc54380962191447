#include "sim/random.h"

#include <cmath>

namespace jcsweep::sim {

std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t hash = 0xCBF29CE484222325ULL;  // offset basis
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001B3ULL;  // FNV prime
  }
  return hash;
}

std::uint64_t DeriveSeed(std::uint64_t root, std::string_view label) {
  return Mix64(Mix64(root) ^ Fnv1a64(label));
}

NormalStream::NormalStream(std::uint64_t seed) {
  // SplitMix64 expansion of the seed, as xoshiro's authors recommend.
  std::uint64_t x = seed;
  for (auto& word : state_) {
    x += 0x9E3779B97F4A7C15ULL;
    word = Mix64(x - 0x9E3779B97F4A7C15ULL);
  }
}

std::uint64_t NormalStream::NextBits() {
  auto rotl = [](std::uint64_t v, int k) { return (v << k) | (v >> (64 - k)); };
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

double NormalStream::NextUniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }

double NormalStream::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * NextUniform() - 1.0;
    v = 2.0 * NextUniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

}  // namespace jcsweep::sim
