#pragma once
// Deterministic random numbers. std::normal_distribution is implementation-
// defined (output differs between standard libraries), so Gaussians come from
// our own Box-Muller transform: the same seed gives byte-identical sequences
// on every platform. Scene/IMU randomness uses std::mt19937_64 (fully
// specified by the standard); per-pixel sensor noise uses xoshiro256** for
// speed, seeded per (sequence seed, frame, camera) so frames can be rendered
// in any order on any number of threads with identical output.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

namespace lmsckf::synth {

/// SplitMix64 step: mixes a seed into a well-spread 64-bit value.
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Seed derived from a base seed and up to two stream indices.
inline uint64_t deriveSeed(uint64_t seed, uint64_t a, uint64_t b = 0) {
  uint64_t s = seed ^ (a * 0xD1B54A32D192ED03ULL) ^ (b * 0x8CB92BA72F3D8DD7ULL);
  splitmix64(s);
  return splitmix64(s);
}

/// Uniform in [0, 1) from 53 random bits.
inline double toUnit(uint64_t x) {
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

/// Gaussian source over any 64-bit engine (Box-Muller, both outputs used).
template <typename Engine>
class Gaussian {
 public:
  /// Keeps a pointer to `e`, which must outlive this object.
  explicit Gaussian(Engine& e) : e_(&e) {}
  /// One N(0, 1) sample.
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = toUnit((*e_)());
    const double u2 = toUnit((*e_)());
    if (u1 < 1e-300) u1 = 1e-300;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  Engine* e_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A vector of three draws of `draw()`, drawn z first, then y, then x. The order in which the arguments of a call
/// are evaluated is unspecified (gcc: right to left, clang: left to right), so Eigen::Vector3d(draw(), draw(),
/// draw()) is another sequence with each compiler; this is gcc's order in sequenced statements, so a seed gives
/// the same vectors with every compiler and gcc builds keep the ones they had.
template <typename Draw>
Eigen::Vector3d drawVector3(Draw&& draw) {
  const double z = draw();
  const double y = draw();
  const double x = draw();
  return Eigen::Vector3d(x, y, z);
}

/// Two draws of `draw()`, y first (see drawVector3).
template <typename Draw>
Eigen::Vector2d drawVector2(Draw&& draw) {
  const double y = draw();
  const double x = draw();
  return Eigen::Vector2d(x, y);
}

/// Uniform in [lo, hi) from a std::mt19937_64 (portable, unlike uniform_real_distribution).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * toUnit(rng());
}

/// Fast standard normals for per-pixel noise: inverse CDF from a 4096-entry
/// table with linear interpolation (16 random bits per sample, tails cut at
/// about 3.7 sigma), four samples per 64-bit draw. Exact enough for sensor
/// noise, about 10x cheaper than Box-Muller.
class FastNormalTable {
 public:
  /// The process-wide table (built on first use; thread-safe, read-only afterwards).
  static const FastNormalTable& instance() {
    static const FastNormalTable t;
    return t;
  }
  /// 16 uniform bits -> N(0, 1) sample.
  float operator()(uint32_t bits16) const {
    const uint32_t i = bits16 >> 4;  // 12-bit index
    const float f = static_cast<float>(bits16 & 15u) * (1.0f / 16.0f);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

 private:
  FastNormalTable() {
    // Quantiles at (i + 0.5) / 4097 by bisection on erfc (once per process).
    for (int i = 0; i <= 4096; ++i) {
      const double p = (i + 0.5) / 4097.0;
      double lo = -9.0, hi = 9.0;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      table_[i] = static_cast<float>(0.5 * (lo + hi));
    }
  }
  float table_[4097];
};

/// xoshiro256** (Blackman & Vigna), fast generator for per-pixel noise.
class Xoshiro256 {
 public:
  using result_type = uint64_t;
  /// State from four SplitMix64 steps of `seed`.
  explicit Xoshiro256(uint64_t seed) {
    for (auto& v : s_) v = splitmix64(seed);
  }
  uint64_t operator()() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

/// Per-pixel standard normals: FastNormalTable fed 16 bits at a time from one
/// xoshiro256** draw (four samples per draw), plus uniform draws.
class PixelNoise {
 public:
  explicit PixelNoise(uint64_t seed) : eng_(seed) {}
  /// One approximately N(0, 1) sample (FastNormalTable).
  double gauss() {
    if (left_ == 0) bits_ = eng_(), left_ = 4;
    --left_;
    const uint32_t b = static_cast<uint32_t>(bits_ & 0xFFFFu);
    bits_ >>= 16;
    return static_cast<double>(normal_(b));
  }
  /// Uniform in [0, 1) from a fresh draw (the buffered bits are kept for gauss()).
  double uniform() { return toUnit(eng_()); }

 private:
  Xoshiro256 eng_;
  const FastNormalTable& normal_ = FastNormalTable::instance();
  uint64_t bits_ = 0;
  int left_ = 0;
};

}  // namespace lmsckf::synth
