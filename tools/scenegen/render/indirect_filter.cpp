// SPDX-License-Identifier: Apache-2.0
#include "render/indirect_filter.hpp"

#include <cmath>
#include <cstddef>

#include "render/row_parallel.hpp"
#include "render/vec3.hpp"

namespace panonav::scenegen {
namespace {

Vec3f at(const std::vector<float>& plane, std::size_t i) {
  return {plane[3 * i], plane[3 * i + 1], plane[3 * i + 2]};
}

// How much pixel q may lend to pixel p: on p's plane (within a few percent of p's distance)
// and facing the same way.
float geometry_weight(const ColourParts& g, std::size_t q, Vec3f pp, Vec3f np, float scale) {
  const Vec3f pq = at(g.position, q);
  if (!std::isfinite(pq.x)) return 0.0f;
  const float off_plane = std::abs(dot(np, pq - pp)) / scale;
  if (off_plane > 3.0f) return 0.0f;
  float facing = dot(np, at(g.normal, q));
  if (facing <= 0.0f) return 0.0f;
  facing *= facing;
  facing *= facing;
  facing *= facing;  // ^8: 30 degrees apart keeps a third
  return facing / (1.0f + off_plane * off_plane);
}

// One pass along x (wrapping around the panorama) or y (clamped at the poles).
void filter_rows(const ColourParts& g, const std::vector<float>& in,
                 const std::vector<float>& in_weight, bool along_x, int radius,
                 const std::vector<float>& taps, int v0, int v1, std::vector<float>& out,
                 std::vector<float>& out_weight) {
  const int w = g.width, h = g.height;
  for (int v = v0; v < v1; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      const Vec3f pp = at(g.position, p);
      if (!std::isfinite(pp.x)) {
        for (int c = 0; c < 3; ++c) out[3 * p + c] = in[3 * p + c];
        out_weight[p] = in_weight[p];
        continue;
      }
      const Vec3f np = at(g.normal, p);
      // Neighbouring pixels of one plane lie off each other's plane by rounding only, while
      // a step between two surfaces grows with the distance; a few percent of it separates.
      const float scale = 0.03f * length(pp - g.camera) + 0.005f;
      Vec3f sum;
      float total = 0.0f;
      for (int k = -radius; k <= radius; ++k) {
        int uu = u, vv = v;
        if (along_x) {
          uu = ((u + k) % w + w) % w;
        } else {
          vv = v + k;
          if (vv < 0 || vv >= h) continue;
        }
        const std::size_t q = static_cast<std::size_t>(vv) * w + uu;
        if (in_weight[q] <= 0.0f) continue;
        const float wq = taps[k + radius] * in_weight[q] *
                         (q == p ? 1.0f : geometry_weight(g, q, pp, np, scale));
        sum += at(in, q) * wq;
        total += wq;
      }
      const Vec3f r = total > 0.0f ? sum * (1.0f / total) : Vec3f{};
      out[3 * p] = r.x;
      out[3 * p + 1] = r.y;
      out[3 * p + 2] = r.z;
      out_weight[p] = total > 0.0f ? in_weight[p] : 0.0f;
    }
  }
}

}  // namespace

void compose_colour(const ColourParts& g, int radius, int threads, std::vector<float>& hdr) {
  const std::size_t n = static_cast<std::size_t>(g.width) * g.height;
  std::vector<float> incoming = g.incoming;
  if (radius > 0) {
    std::vector<float> taps(2 * radius + 1);
    const float sigma = 0.5f * static_cast<float>(radius) + 0.5f;
    for (int k = -radius; k <= radius; ++k) {
      taps[k + radius] = std::exp(-0.5f * static_cast<float>(k * k) / (sigma * sigma));
    }
    std::vector<float> tmp(3 * n), tmp_weight(n), weight_out(n);
    parallel_rows(g.height, threads, [&](int v0, int v1) {
      filter_rows(g, g.incoming, g.incoming_weight, true, radius, taps, v0, v1, tmp, tmp_weight);
    });
    parallel_rows(g.height, threads, [&](int v0, int v1) {
      filter_rows(g, tmp, tmp_weight, false, radius, taps, v0, v1, incoming, weight_out);
    });
  }
  hdr.resize(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) {
    hdr[i] = g.direct[i] + g.modulation[i] * incoming[i];
  }
}

}  // namespace panonav::scenegen
