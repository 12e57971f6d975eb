// SPDX-License-Identifier: Apache-2.0
// Counts calls of the replaceable global operator new (alloc_counter.cpp replaces it for the
// whole test binary) while a CountAllocations object is alive on any thread.
#pragma once

#include <cstddef>

namespace panonav::fft::testing {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  std::size_t count() const;
};

}  // namespace panonav::fft::testing
