// SPDX-License-Identifier: Apache-2.0
// Counts heap allocations made by this process (operator new in all its forms, and malloc,
// calloc, realloc where the C library lets us wrap them). Link alloc_counter.cpp into a test
// binary to install the hooks.
#pragma once

#include <cstdint>

namespace panonav::testing {

std::uint64_t allocation_count();
// True if malloc-family calls are counted too (not under AddressSanitizer, which owns malloc).
bool counts_malloc();

}  // namespace panonav::testing
