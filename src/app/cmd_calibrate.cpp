// SPDX-License-Identifier: Apache-2.0
// `panonav calibrate MODEL DIR --out RANGES.json [--limit N] [--threads N] [--resize F]`: runs an
// fp32 model as the int8 graph's calibration graph (EngineOptions::calibrate) over a folder of
// panoramas (a scenegen folder's frames, or any PNG/JPEG files, resized as `infer` does) and writes
// the observed range of every tensor the int8 graph quantises, plus how each int8 convolution is
// made from the fp32 tensors. tools/quantize.py reads this file (docs/QUANTISATION.md,
// "Calibration").
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/json_text.hpp"
#include "app/network_input.hpp"
#include "app/replay_frames.hpp"
#include "base/file_io.hpp"
#include "codecs/image_file.hpp"
#include "nn/calibration.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

// Enough digits for a double to round-trip.
std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

int cmd_calibrate(const Args& args) {
  auto threads = args.get_int("threads");
  if (!threads) return fail(threads.status());
  auto limit = args.get_int_or("limit", 0);  // 0: every scene
  if (!limit) return fail(limit.status());
  const std::string& model_path = args.positional()[0];
  const std::string& dir = args.positional()[1];
  const std::string out_path = args.get("out");

  auto resize = parse_resize_filter(args.get("resize"));
  if (!resize) return fail(resize.status());
  // Any folder of panoramas: a scenegen folder's NNNNNN_rgb.png, else every PNG/JPEG.
  auto frames = list_replay_frames(dir);
  if (!frames) return fail(frames.status());
  if (*limit > 0 && frames->size() > static_cast<std::size_t>(*limit)) {
    frames->resize(static_cast<std::size_t>(*limit));
  }
  auto model = Model::load(model_path);
  if (!model) return fail(model.status());
  const FredsnetConfig& cfg = model->config();
  EngineOptions opts;
  opts.threads = *threads;
  auto engine = nn::create_calibration_engine(*model, opts);
  if (!engine) return fail(engine.status());

  std::vector<float> input;
  for (const ReplayFrame& f : *frames) {
    auto image = codecs::read_image_file(f.image);
    if (!image) return fail(image.status());
    if (Status s = image_to_network_input(*image, cfg.input_w, cfg.input_h, *resize, input); !s) {
      return fail(Status(s.code(), f.image + ": " + s.message()));
    }
    InferenceOutputs out;
    if (Status s = engine->run(input.data(), 0, &out); !s) return fail(s);
  }

  const std::string inputs[] = {model_path};
  auto out = AtomicOutputFile::create(out_path, inputs);
  if (!out) return fail(out.status());
  std::FILE* fp = out->stream();
  std::fprintf(fp, "{\"model\": %s, \"scenes\": %s, \"frames\": %zu,\n \"activations\": {",
               json_quote(model_path).c_str(), json_quote(dir).c_str(), frames->size());
  bool first = true;
  for (const ActivationRange& r : nn::activation_ranges(*engine)) {
    std::fprintf(fp,
                 "%s\n  %s: {\"min\": %s, \"max\": %s, \"mean_min\": %s, \"mean_max\": %s, "
                 "\"p999_lo\": %s, \"p999_hi\": %s, \"p9999_lo\": %s, \"p9999_hi\": %s}",
                 first ? "" : ",", json_quote(r.name).c_str(), number(r.min).c_str(),
                 number(r.max).c_str(), number(r.mean_min).c_str(), number(r.mean_max).c_str(),
                 number(r.p999_lo).c_str(), number(r.p999_hi).c_str(), number(r.p9999_lo).c_str(),
                 number(r.p9999_hi).c_str());
    first = false;
  }
  std::fprintf(fp, "},\n \"convs\": [");
  first = true;
  for (const QuantisedConv& c : nn::quantised_convs(*engine)) {
    std::fprintf(fp,
                 "%s\n  {\"store\": %s, \"bias\": %s, \"bn\": %s, \"bn_scale_only\": %s, "
                 "\"input\": %s, \"group\": %s, \"output\": %s, \"prelu\": %s}",
                 first ? "" : ",", json_quote(c.store).c_str(), json_quote(c.bias).c_str(),
                 json_quote(c.bn).c_str(), c.bn_scale_only ? "true" : "false",
                 json_quote(c.input).c_str(), json_quote(c.group).c_str(),
                 json_quote(c.output).c_str(), json_quote(c.prelu).c_str());
    first = false;
  }
  std::fprintf(fp, "]}\n");
  if (Status s = out->commit(); !s) return fail(s);
  std::printf("calibrated %zu tensors over %zu frames -> %s\n",
              nn::activation_ranges(*engine).size(), frames->size(), out_path.c_str());
  return 0;
}

}  // namespace panonav::app
