// SPDX-License-Identifier: Apache-2.0
#include "nav/self_mask.hpp"

#include <algorithm>
#include <new>
#include <string>

namespace panonav::nav {
namespace {

// Binary erosion (grow = false) or dilation with a (2r+1)^2 square, separably: a running count
// of set pixels along rows, then along columns. Only pixels inside the image count, so the body
// where it meets the image's bottom edge is not eroded away.
void morph(std::vector<std::uint8_t>& m, int w, int h, int r, bool grow) {
  if (r <= 0) return;
  std::vector<std::uint8_t> tmp(m.size());
  auto pass = [&](const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out, int len,
                  int lines, std::size_t step, std::size_t line_step) {
    for (int l = 0; l < lines; ++l) {
      const std::size_t base = static_cast<std::size_t>(l) * line_step;
      int count = 0;
      for (int i = 0; i < std::min(r, len); ++i) count += in[base + i * step] != 0;
      for (int i = 0; i < len; ++i) {
        if (i + r < len) count += in[base + static_cast<std::size_t>(i + r) * step] != 0;
        if (i - r - 1 >= 0) count -= in[base + static_cast<std::size_t>(i - r - 1) * step] != 0;
        const int inside = std::min(i + r, len - 1) - std::max(i - r, 0) + 1;
        out[base + static_cast<std::size_t>(i) * step] =
            (grow ? count > 0 : count == inside) ? 255 : 0;
      }
    }
  };
  pass(m, tmp, w, h, 1, static_cast<std::size_t>(w));
  pass(tmp, m, h, w, static_cast<std::size_t>(w), 1);
}

template <typename View, int kChannels>
Result<std::vector<std::uint8_t>> from_frames(std::span<const View> frames,
                                              const SelfMaskOptions& o) {
  if (frames.size() < 2) return invalid_argument("self mask: needs at least 2 frames");
  const int w = frames[0].width, h = frames[0].height;
  if (w <= 0 || h <= 0) return invalid_argument("self mask: the first frame has no pixels");
  for (const View& f : frames) {
    if (f.data == nullptr || f.width != w || f.height != h ||
        f.row_stride < static_cast<std::size_t>(w) * kChannels) {
      return invalid_argument("self mask: every frame must be " + std::to_string(w) + "x" +
                              std::to_string(h) + " with data");
    }
  }
  if (o.threshold < 0 || o.open_radius < 0 || o.close_radius < 0) {
    return invalid_argument("self mask: threshold and radii must be >= 0");
  }
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<std::uint8_t> mask;
  try {
    std::vector<std::uint8_t> lo(n * kChannels, 255), hi(n * kChannels, 0);
    for (const View& f : frames) {
      for (int v = 0; v < h; ++v) {
        const std::uint8_t* row = f.row(v);
        const std::size_t base = static_cast<std::size_t>(v) * w * kChannels;
        for (int i = 0; i < w * kChannels; ++i) {
          lo[base + i] = std::min(lo[base + i], row[i]);
          hi[base + i] = std::max(hi[base + i], row[i]);
        }
      }
    }
    mask.assign(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
      bool still = true;
      for (int c = 0; c < kChannels; ++c) {
        still = still && hi[p * kChannels + c] - lo[p * kChannels + c] <= o.threshold;
      }
      mask[p] = still ? 255 : 0;
    }
    morph(mask, w, h, o.open_radius, false);
    morph(mask, w, h, o.open_radius, true);
    morph(mask, w, h, o.close_radius, true);
    morph(mask, w, h, o.close_radius, false);
    if (o.connected_to_nadir) {
      // Flood fill from the bottom row over set pixels (4-connected; the panorama wraps left to
      // right); what it does not reach is cleared.
      std::vector<std::uint8_t> keep(n, 0);
      std::vector<std::size_t> stack;
      for (int u = 0; u < w; ++u) {
        const std::size_t p = static_cast<std::size_t>(h - 1) * w + u;
        if (mask[p] != 0) {
          keep[p] = 1;
          stack.push_back(p);
        }
      }
      while (!stack.empty()) {
        const std::size_t p = stack.back();
        stack.pop_back();
        const int u = static_cast<int>(p % w), v = static_cast<int>(p / w);
        const std::size_t nb[4] = {
            static_cast<std::size_t>(v) * w + (u + 1) % w,
            static_cast<std::size_t>(v) * w + (u + w - 1) % w,
            v > 0 ? p - w : p,
            v + 1 < h ? p + w : p,
        };
        for (std::size_t q : nb) {
          if (mask[q] != 0 && keep[q] == 0) {
            keep[q] = 1;
            stack.push_back(q);
          }
        }
      }
      for (std::size_t p = 0; p < n; ++p) mask[p] = keep[p] != 0 ? 255 : 0;
    }
  } catch (const std::bad_alloc&) {
    return resource_exhausted("self mask: no memory for a " + std::to_string(w) + "x" +
                              std::to_string(h) + " mask");
  }
  return mask;
}

}  // namespace

Result<std::vector<std::uint8_t>> self_mask_from_frames(std::span<const vision::ImageView> rgb,
                                                        const SelfMaskOptions& options) {
  return from_frames<vision::ImageView, 3>(rgb, options);
}

Result<std::vector<std::uint8_t>> self_mask_from_frames(std::span<const vision::GrayView> grey,
                                                        const SelfMaskOptions& options) {
  return from_frames<vision::GrayView, 1>(grey, options);
}

}  // namespace panonav::nav
