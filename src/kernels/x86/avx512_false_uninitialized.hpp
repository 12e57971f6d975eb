// SPDX-License-Identifier: Apache-2.0
// Included first by the AVX-512 files. GCC 12's AVX-512 intrinsics start their results from
// _mm512_undefined_*(), which it then reports as used uninitialized once inlined; the warning
// is false, so it is off for the rest of each file that includes this (no push/pop on purpose).
#pragma once

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
