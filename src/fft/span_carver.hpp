// SPDX-License-Identifier: Apache-2.0
// Hands out 64-byte aligned pieces of one caller-owned byte span. With a null base it only
// measures, so the byte count a plan reports and the layout it builds come from the same code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace panonav::fft::detail {

inline constexpr std::size_t kCarveAlign = 64;

class SpanCarver {
 public:
  // Measuring mode: take() returns nullptr but still advances.
  SpanCarver() = default;
  explicit SpanCarver(std::span<std::byte> span) : base_(span.data()), capacity_(span.size()) {}

  // Room for `count` objects of T at the next 64-byte boundary; nullptr when measuring or
  // when the span is too small (overflowed() then reports it).
  template <typename T>
  T* take(std::size_t count) {
    const std::size_t start = (used_ + kCarveAlign - 1) / kCarveAlign * kCarveAlign;
    used_ = start + count * sizeof(T);
    if (base_ == nullptr || used_ > capacity_) return nullptr;
    return reinterpret_cast<T*>(base_ + start);
  }

  std::size_t used() const { return used_; }
  bool measuring() const { return base_ == nullptr; }
  bool overflowed() const { return base_ != nullptr && used_ > capacity_; }

 private:
  std::byte* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
};

inline bool is_aligned(const void* p, std::size_t a = kCarveAlign) {
  return reinterpret_cast<std::uintptr_t>(p) % a == 0;
}

}  // namespace panonav::fft::detail
