#pragma once
// Reproducible random numbers for generated datasets: the same seed gives the same bytes on every
// platform with IEEE doubles. std::mt19937_64 is fully specified by the standard; the
// distributions (std::normal_distribution, std::uniform_real_distribution) are not, and differ
// between libstdc++, libc++ and MSVC -- so the transforms are written here:
//   uniform(): 53 random bits -> [0, 1) exactly (x >> 11) * 2^-53;
//   normal():  Marsaglia's polar method on two uniforms in (-1, 1) (sqrt and log only; sqrt is
//              correctly rounded by IEEE 754, glibc's log is accurate to < 1 ulp).
// Every noise source gets its own stream, seeded from the dataset seed and the source's name
// (stream_seed), so adding a sensor or an input does not change the others.

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace hydroid {

/// 64-bit FNV-1a of `text` mixed with `seed`: the seed of the stream named `text`.
inline std::uint64_t stream_seed(std::uint64_t seed, const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // SplitMix64 finaliser over seed ^ hash, so nearby seeds give unrelated streams.
  std::uint64_t z = seed ^ h;
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal (mean 0, standard deviation 1), Marsaglia polar method.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hydroid
