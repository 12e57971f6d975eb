// SPDX-License-Identifier: Apache-2.0
// A test binary that links allocation_counter.cpp counts every call of the global operator new,
// so a test can prove that a per-frame function allocates nothing.
#pragma once

namespace panonav::testing {

long allocation_count();

}  // namespace panonav::testing
