// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <cstring>

#include "app/commands.hpp"

namespace panonav::app {

int fail(const Status& status) {
  std::fprintf(stderr, "panonav: %s\n", status.to_string().c_str());
  return 1;
}

int usage(const char* text) {
  std::fprintf(stderr, "usage: %s\n", text);
  return 2;
}

}  // namespace panonav::app

int main(int argc, char** argv) {
  using namespace panonav::app;
  const char* kUsage =
      "panonav COMMAND ...\n"
      "  infer MODEL IMAGE --out DIR [--threads N]   depth, logits and labels of one panorama\n"
      "  bench MODEL [--threads N] [--frames K] [--json]   time, MACs and memory per layer\n"
      "  sectors DEPTH.npy LABELS.png [--config FILE] [--json] [--plot FILE.png]   free space\n"
      "  eval MODEL DIR [--json] [--threads N] [--limit N] [--sectors-config FILE]   accuracy on "
      "scenegen scenes\n"
      "  record --device /dev/videoN --frames K --out FILE [--format F] [--width W --height H]   "
      "raw camera recording\n"
      "  replay [--model MODEL] [--frames DIR] --out OUTDIR [--threads N] [--config FILE]   "
      "frames through the daemon's path: summaries, can.log, overlays\n"
      "  run --config FILE [--check]   the daemon: camera -> sectors -> CAN\n"
      "  calibrate MODEL DIR --out RANGES.json [--limit N] [--threads N]   int8 activation "
      "ranges (tools/quantize.py)";
  if (argc < 2) return usage(kUsage);
  if (std::strcmp(argv[1], "infer") == 0) return cmd_infer(argc, argv);
  if (std::strcmp(argv[1], "bench") == 0) return cmd_bench(argc, argv);
  if (std::strcmp(argv[1], "sectors") == 0) return cmd_sectors(argc, argv);
  if (std::strcmp(argv[1], "eval") == 0) return cmd_eval(argc, argv);
  if (std::strcmp(argv[1], "record") == 0) return cmd_record(argc, argv);
  if (std::strcmp(argv[1], "replay") == 0) return cmd_replay(argc, argv);
  if (std::strcmp(argv[1], "run") == 0) return cmd_run(argc, argv);
  if (std::strcmp(argv[1], "calibrate") == 0) return cmd_calibrate(argc, argv);
  if (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    std::printf("usage: %s\n", kUsage);
    return 0;
  }
  std::fprintf(stderr, "panonav: unknown command '%s'\n", argv[1]);
  return usage(kUsage);
}
