// SPDX-License-Identifier: Apache-2.0
// Rows of an image split over threads in blocks taken from a shared counter. For loops whose
// rows are independent, so that the result is the same for any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace panonav::scenegen {

// body(v0, v1) for blocks [v0, v1) covering [0, height); the calling thread works too.
template <typename F>
void parallel_rows(int height, int threads, F&& body, int block = 8) {
  if (threads <= 1 || height <= block) {
    body(0, height);
    return;
  }
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int v = next.fetch_add(block); v < height; v = next.fetch_add(block)) {
      body(v, std::min(height, v + block));
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
}

}  // namespace panonav::scenegen
