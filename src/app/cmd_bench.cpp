// SPDX-License-Identifier: Apache-2.0
// `panonav bench MODEL [--threads N] [--frames K] [--isa NAME] [--peak] [--json]`: per-layer and
// total time, MACs, GMAC/s and memory of the engine on a fixed synthetic input.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/fma_peak.hpp"
#include "app/int8_peak.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

struct KindTotal {
  double ms = 0;
  std::uint64_t macs = 0;
  int count = 0;
};

// Peak of `threads` threads running a register-only loop at once (cores may share a clock
// budget). `one(const char** name)` measures one thread.
template <typename One>
double measure_peak(int threads, const char** name, One one) {
  std::vector<double> each(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&each, &one, t] {
      const char* ignored;
      each[static_cast<std::size_t>(t)] = one(&ignored);
    });
  }
  each[0] = one(name);
  for (auto& th : pool) th.join();
  double sum = 0;
  for (double e : each) sum += e;
  return sum;
}

}  // namespace

int cmd_bench(const Args& args) {
  auto threads = args.get_int("threads");
  auto frames = args.get_int("frames");
  if (!threads) return fail(threads.status());
  if (!frames) return fail(frames.status());
  auto model = Model::load(args.positional()[0]);
  if (!model) return fail(model.status());
  auto engine_opts = engine_options(args);
  if (!engine_opts) return fail(engine_opts.status());
  EngineOptions opts = *engine_opts;
  opts.profile = true;
  auto engine = Engine::create(*model, opts);
  if (!engine) return fail(engine.status());

  const FredsnetConfig& cfg = model->config();
  std::vector<float> input(static_cast<std::size_t>(cfg.input_h) * cfg.input_w * 3);
  for (std::size_t i = 0; i < input.size(); ++i) {
    input[i] = static_cast<float>((i * 2654435761u) % 1000u) / 1000.0f;
  }
  InferenceOutputs out;
  // One warm-up frame: first-touch page faults of the arena are not inference.
  if (Status s = engine->run(input.data(), 0, &out); !s) return fail(s);

  std::vector<double> ms;
  std::vector<double> layer_ms(engine->profile().size(), 0.0);
  for (int f = 0; f < *frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Status s = engine->run(input.data(), 0, &out); !s) return fail(s);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    for (std::size_t i = 0; i < layer_ms.size(); ++i) layer_ms[i] += engine->profile()[i].ms;
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double gmac = static_cast<double>(engine->macs_per_frame()) * 1e-9;
  const MemoryReport mem = engine->memory();

  // Both peaks, whatever the precision: an fp32 and an int8 engine are compared against
  // the machine, not only against each other.
  const char* peak_isa = "";
  const char* int8_peak_insn = "";
  double peak = 0.0, int8_peak = 0.0;
  if (args.flag("peak")) {
    peak = measure_peak(engine->threads(), &peak_isa,
                        [](const char** n) { return measure_fp32_peak_gmacs(0.5, n); });
    auto isa = kernels::parse_isa(engine->isa_name());
    if (!isa) return fail(isa.status());
    int8_peak = measure_peak(engine->threads(), &int8_peak_insn, [&isa](const char** n) {
      return measure_int8_peak_gmacs(*isa, 0.5, n);
    });
  }
  const double gmacs = gmac / (median * 1e-3);

  std::map<std::string, KindTotal> kinds;
  for (std::size_t i = 0; i < layer_ms.size(); ++i) {
    KindTotal& k = kinds[engine->profile()[i].kind];
    k.ms += layer_ms[i] / *frames;
    k.macs += engine->profile()[i].macs;
    ++k.count;
  }
  // The int8 peak is a figure for the int8 convolutions only (the float islands' 1x1s are
  // fp32): their MACs over the whole frame time, as the fp32 fraction counts every conv.
  const auto s8 = kinds.find("s8conv");
  const double s8_gmac = s8 == kinds.end() ? 0.0 : static_cast<double>(s8->second.macs) * 1e-9;
  const double s8_gmacs = s8_gmac / (median * 1e-3);

  if (args.flag("json")) {
    std::printf(
        "{\"ms_per_frame\": %.3f, \"ms_min\": %.3f, \"ms_max\": %.3f, "
        "\"gmac_per_frame\": %.4f, \"gmac_per_s\": %.3f, \"arena_bytes\": %zu, "
        "\"arena_lower_bound_bytes\": %zu, \"weight_bytes\": %zu, \"threads\": %d, "
        "\"frames\": %d, \"isa\": \"%s\", \"precision\": \"%s\", ",
        median, sorted.front(), sorted.back(), gmac, gmacs, mem.arena_bytes,
        mem.arena_lower_bound_bytes, mem.weight_bytes, engine->threads(), *frames,
        engine->isa_name(), precision_name(cfg.precision));
    std::printf("\"s8conv_gmac_per_frame\": %.4f, ", s8_gmac);
    if (peak > 0) {
      std::printf("\"peak_gmac_per_s\": %.2f, \"peak_isa\": \"%s\", \"percent_of_peak\": %.1f, ",
                  peak, peak_isa, 100.0 * gmacs / peak);
      std::printf(
          "\"int8_peak_gmac_per_s\": %.2f, \"int8_peak_instruction\": \"%s\", "
          "\"percent_of_int8_peak\": %.1f, ",
          int8_peak, int8_peak_insn, 100.0 * s8_gmacs / int8_peak);
    }
    std::printf("\"kinds\": {");
    bool first = true;
    for (const auto& [name, k] : kinds) {
      std::printf("%s\"%s\": {\"ms\": %.3f, \"gmac\": %.4f, \"count\": %d}", first ? "" : ", ",
                  name.c_str(), k.ms, static_cast<double>(k.macs) * 1e-9, k.count);
      first = false;
    }
    std::printf("}}\n");
    return 0;
  }

  std::printf("model        %s (%dx%d, %s)\n", args.positional()[0].c_str(), cfg.input_w,
              cfg.input_h, precision_name(cfg.precision));
  std::printf("engine       %d thread(s), %s kernels\n", engine->threads(), engine->isa_name());
  std::printf("time         %.2f ms/frame median of %d (min %.2f, max %.2f)\n", median, *frames,
              sorted.front(), sorted.back());
  std::printf("work         %.3f GMAC/frame, %.2f GMAC/s\n", gmac, gmacs);
  if (peak > 0) {
    std::printf("peak         %.2f GMAC/s fp32 FMA (%s, %d thread(s)): %.1f%% of peak\n", peak,
                peak_isa, engine->threads(), 100.0 * gmacs / peak);
    std::printf(
        "int8 peak    %.2f GMAC/s %s (%d thread(s)): int8 convs %.3f GMAC/frame, "
        "%.1f%% of it\n",
        int8_peak, int8_peak_insn, engine->threads(), s8_gmac, 100.0 * s8_gmacs / int8_peak);
  }
  std::printf("arena        %zu bytes planned, lower bound %zu (%.3fx)\n", mem.arena_bytes,
              mem.arena_lower_bound_bytes,
              static_cast<double>(mem.arena_bytes) /
                  static_cast<double>(std::max<std::size_t>(1, mem.arena_lower_bound_bytes)));
  std::printf("weights      %zu bytes packed\n\n", mem.weight_bytes);
  std::printf("%-10s %8s %10s %10s %8s\n", "kind", "layers", "ms", "GMAC", "GMAC/s");
  for (const auto& [name, k] : kinds) {
    std::printf("%-10s %8d %10.2f %10.3f %8.2f\n", name.c_str(), k.count, k.ms,
                static_cast<double>(k.macs) * 1e-9,
                k.ms > 0 ? static_cast<double>(k.macs) * 1e-9 / (k.ms * 1e-3) : 0.0);
  }
  // The slowest layers, where the time goes.
  std::vector<std::size_t> order(layer_ms.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return layer_ms[a] > layer_ms[b]; });
  std::printf("\n%-58s %9s %9s %8s\n", "slowest layers", "ms", "GMAC", "GMAC/s");
  for (std::size_t r = 0; r < std::min<std::size_t>(20, order.size()); ++r) {
    const std::size_t i = order[r];
    const LayerProfile& p = engine->profile()[i];
    const double lms = layer_ms[i] / *frames;
    std::printf("%-58.58s %9.3f %9.4f %8.2f\n", p.name.c_str(), lms,
                static_cast<double>(p.macs) * 1e-9,
                lms > 0 ? static_cast<double>(p.macs) * 1e-9 / (lms * 1e-3) : 0.0);
  }
  return 0;
}

}  // namespace panonav::app
