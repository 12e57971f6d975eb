// SPDX-License-Identifier: Apache-2.0
#include "render/bench/bench_textures.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "render/sampling.hpp"

namespace panonav::scenegen::bench {
namespace {

// Value noise on a lattice of `period` cells that repeats, so a texture built from it tiles.
class TiledNoise {
 public:
  TiledNoise(std::uint64_t seed, int period) : seed_(seed), period_(period) {}
  // x, y in cells; smooth interpolation of lattice values in [0, 1].
  double at(double x, double y) const {
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = smooth(x - fx), ty = smooth(y - fy);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const double a = lattice(ix, iy), b = lattice(ix + 1, iy);
    const double c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
    return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
  }
  // Octaves at doubling frequency (the period doubles too, so every octave still tiles).
  double fractal(double x, double y, int octaves) const {
    double sum = 0.0, amp = 0.5, norm = 0.0;
    TiledNoise octave = *this;
    for (int o = 0; o < octaves; ++o) {
      sum += amp * octave.at(x, y);
      norm += amp;
      x *= 2;
      y *= 2;
      amp *= 0.5;
      octave.period_ *= 2;
      octave.seed_ += 0x51ED;
    }
    return sum / norm;
  }

 private:
  static double smooth(double t) { return t * t * (3 - 2 * t); }
  double lattice(int x, int y) const {
    const auto wx = static_cast<std::uint64_t>(((x % period_) + period_) % period_);
    const auto wy = static_cast<std::uint64_t>(((y % period_) + period_) % period_);
    return static_cast<double>(hash_key(seed_, wx, wy) >> 11) * 0x1.0p-53;
  }
  std::uint64_t seed_;
  int period_;
};

TextureImage blank(const char* name, int size) {
  TextureImage t;
  t.name = name;
  t.width = t.height = size;
  t.rgb.resize(static_cast<std::size_t>(size) * size * 3);
  return t;
}

void put(TextureImage& t, int x, int y, double r, double g, double b) {
  std::uint8_t* p = &t.rgb[(static_cast<std::size_t>(y) * t.width + x) * 3];
  p[0] = static_cast<std::uint8_t>(std::lround(std::clamp(r, 0.0, 1.0) * 255));
  p[1] = static_cast<std::uint8_t>(std::lround(std::clamp(g, 0.0, 1.0) * 255));
  p[2] = static_cast<std::uint8_t>(std::lround(std::clamp(b, 0.0, 1.0) * 255));
}

}  // namespace

TextureImage plank_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural planks", size);
  const TiledNoise grain(seed, 4), tone(seed + 1, 8);
  constexpr int kPlanks = 4;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = static_cast<double>(x) / size, v = static_cast<double>(y) / size;
      const int plank = static_cast<int>(u * kPlanks);
      // Boards end at staggered places; each piece has its own shade.
      const double stagger = 0.37 * plank;
      const int piece = static_cast<int>(std::floor(v + stagger) * 2);
      const double shade =
          0.8 + 0.35 * (static_cast<double>(hash_key(seed, plank, piece) >> 40) * 0x1.0p-24);
      const double lines = 0.5 + 0.5 * std::sin(2 * std::numbers::pi *
                                                (40 * u + 6 * grain.fractal(u * 4, v * 4, 3)));
      double k = shade * (0.82 + 0.12 * lines + 0.12 * tone.fractal(u * 8, v * 8, 2));
      const double across = u * kPlanks - plank;
      const double along = (v + stagger) * 2 - std::floor((v + stagger) * 2);
      if (across < 0.015 || across > 0.985 || along < 0.006) k *= 0.45;  // the joints
      put(t, x, y, 0.62 * k, 0.42 * k, 0.26 * k);
    }
  }
  return t;
}

TextureImage plaster_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural plaster", size);
  const TiledNoise noise(seed, 8);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double n = noise.fractal(8.0 * x / size, 8.0 * y / size, 4);
      const double k = 0.9 + 0.1 * n;
      put(t, x, y, k, k, k);
    }
  }
  return t;
}

TextureImage fabric_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural fabric", size);
  const TiledNoise noise(seed, 16);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const bool warp = ((x / 2) + (y / 2)) % 2 == 0;
      const double k =
          (warp ? 0.92 : 0.78) * (0.85 + 0.15 * noise.fractal(16.0 * x / size, 16.0 * y / size, 2));
      put(t, x, y, k, k, k);
    }
  }
  return t;
}

TextureImage grain_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural wood", size);
  const TiledNoise noise(seed, 4);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = static_cast<double>(x) / size, v = static_cast<double>(y) / size;
      const double ring = 0.5 + 0.5 * std::sin(2 * std::numbers::pi *
                                               (12 * v + 3 * noise.fractal(u * 4, v * 4, 3)));
      const double k = 0.75 + 0.25 * ring;
      put(t, x, y, 0.55 * k, 0.36 * k, 0.2 * k);
    }
  }
  return t;
}

TextureImage rug_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural rug", size);
  const TiledNoise noise(seed, 32);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = static_cast<double>(x) / size, v = static_cast<double>(y) / size;
      const double edge = std::min({u, v, 1 - u, 1 - v});
      const double fibre = 0.85 + 0.15 * noise.fractal(32 * u, 32 * v, 2);
      double r = 0.55, g = 0.12, b = 0.12;  // a red field
      if (edge < 0.08) {
        r = 0.12, g = 0.15, b = 0.35;  // a blue border
      } else if (edge < 0.1) {
        r = g = b = 0.8;
      } else {
        const double d = std::abs(u - 0.5) + std::abs(v - 0.5);
        if (std::fmod(d * 10, 1.0) < 0.25) r = 0.8, g = 0.65, b = 0.3;  // gold diamonds
      }
      put(t, x, y, r * fibre, g * fibre, b * fibre);
    }
  }
  return t;
}

TextureImage picture_texture(int size, std::uint64_t seed) {
  TextureImage t = blank("procedural picture", size);
  const TiledNoise a(seed, 3), b(seed + 7, 3), c(seed + 9, 3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = static_cast<double>(x) / size, v = static_cast<double>(y) / size;
      if (std::min({u, v, 1 - u, 1 - v}) < 0.06) {
        put(t, x, y, 0.1, 0.08, 0.06);  // the frame
        continue;
      }
      put(t, x, y, 0.2 + 0.7 * a.fractal(3 * u, 3 * v, 3), 0.2 + 0.6 * b.fractal(3 * u, 3 * v, 3),
          0.3 + 0.6 * c.fractal(3 * u, 3 * v, 3));
    }
  }
  return t;
}

}  // namespace panonav::scenegen::bench
