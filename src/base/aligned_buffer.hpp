// SPDX-License-Identifier: Apache-2.0
// An owned, 64-byte aligned, zero-initialised byte buffer allocated once (start-up only).
#pragma once

#include <cstddef>
#include <span>

namespace panonav {

inline constexpr std::size_t kAlign = 64;
inline constexpr std::size_t align_up(std::size_t n, std::size_t a = kAlign) {
  return (n + a - 1) / a * a;
}

class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t bytes);
  ~AlignedBuffer();
  AlignedBuffer(AlignedBuffer&& o) noexcept;
  AlignedBuffer& operator=(AlignedBuffer&& o) noexcept;
  AlignedBuffer(const AlignedBuffer&) = delete;
  AlignedBuffer& operator=(const AlignedBuffer&) = delete;

  std::byte* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::span<std::byte> span() const { return {data_, size_}; }
  // True if allocation failed (a request larger than memory).
  bool failed() const { return size_ != 0 && data_ == nullptr; }

 private:
  std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace panonav
