// SPDX-License-Identifier: Apache-2.0
#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

std::atomic<int> g_active{0};
std::atomic<std::size_t> g_count{0};

void* counted_alloc(std::size_t n) {
  if (g_active.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace panonav::fft::testing {

CountAllocations::CountAllocations() {
  g_count.store(0);
  g_active.fetch_add(1);
}
CountAllocations::~CountAllocations() {
  g_active.fetch_sub(1);
}
std::size_t CountAllocations::count() const {
  return g_count.load();
}

}  // namespace panonav::fft::testing
