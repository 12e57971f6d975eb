// SPDX-License-Identifier: Apache-2.0
// What the fp32 and int8 convolution benchmarks share: CPU-time clocks, register-only peak
// loops (the "% of peak" both report is against a figure measured in the same run), the layer
// shapes' arithmetic, the repeat-and-take-the-median timing loop and the common flags.
#pragma once

#include <time.h>  // clockid_t (POSIX)

#include <functional>
#include <string>

#include "kernels/f32_conv2d.hpp"

namespace panonav::bench {

double cpu_seconds(clockid_t clock);

#if defined(__x86_64__)
// GMAC per CPU second of one core, from 24 independent accumulator chains and no memory
// traffic, for about `seconds`: fp32 FMA on zmm (16 MACs an instruction) or ymm (8), and
// vpdpbusd on zmm (64 int8 MACs an instruction).
double peak_fma_avx512(double seconds);
double peak_fma_avx2(double seconds);
double peak_vnni(double seconds);
#endif

// The best of `runs` short runs: a time slice lost to another process, or a clock that has not
// ramped up yet, only ever lowers a run.
double best_of(double (*peak)(double), int runs, double seconds);

// A square-kernel convolution with "same" padding (k / 2) of an h x w x cin input.
kernels::Conv2dShape conv_shape(int h, int w, int cin, int cout, int k, int stride,
                                kernels::Padding padding);
double conv_macs(const kernels::Conv2dShape& s);

struct Timing {
  double best = 0;        // wall seconds, fastest repetition
  double median = 0;      // wall seconds
  double median_cpu = 0;  // process CPU seconds: idle workers block, so other load does not count
};

// Runs `once` to warm caches and fault in pages, then repeats it at least three times and for
// at least `min_time` seconds (at most 1000 times).
Timing time_repeated(const std::function<void()>& once, double min_time);

struct BenchFlags {
  std::string isa;      // --isa=NAME: the start-up ISA (default: the best this CPU has)
  std::string ukernel;  // --ukernel=NAME: force a micro-kernel
  std::string filter;   // --filter=TEXT: layers whose name contains it
  int max_threads = 2;  // --threads=N: 1..N threads
  double min_time = 0.3;
};

// Takes `arg` into *flags if it is one of the flags above; false if it is not.
bool parse_bench_flag(const std::string& arg, BenchFlags* flags);
// True when `name` passes --filter.
bool selected(const BenchFlags& flags, const char* name);

}  // namespace panonav::bench
