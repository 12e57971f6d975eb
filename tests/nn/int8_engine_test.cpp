// SPDX-License-Identifier: Apache-2.0
// The int8 engine on the demo model: against the fp32 engine on the sample scenes (labels and
// depth within stated tolerances), the same bits for 1-4 threads, no allocation per frame; the
// calibration graph (the int8 graph's operators in fp32) against the fused fp32 graph; and the
// int8 loader's refusals, each naming the tensor or key at fault.
//
// The pair under test is pinned in tests/fixtures/int8/, so that retraining the shipped demo
// model does not move these tolerances: demo-lite-fp32.safetensors is the demo model's first
// trained weights (stage 1, step 2000; models/README.md), and demo-lite-int8.safetensors was
// made from it by
//   build/bin/panonav calibrate demo-lite-fp32.safetensors /work/train/lo --limit 600 --out R.json
//   /usr/bin/python3 tools/quantize.py demo-lite-fp32.safetensors --ranges R.json --range mean
//       --depth-head float --out tests/fixtures/int8/demo-lite-int8.safetensors
// (training-set scenes, seeds disjoint from data/scenes and the held-out set).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/alloc_counter.hpp"
#include "eval/scene_folder.hpp"
#include "eval/scene_images.hpp"
#include "nn/calibration.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

const std::string kFp32 = std::string(PANONAV_FIXTURE_DIR) + "/int8/demo-lite-fp32.safetensors";
const std::string kInt8 = std::string(PANONAV_FIXTURE_DIR) + "/int8/demo-lite-int8.safetensors";
const std::string kScenes = std::string(PANONAV_SOURCE_DIR) + "/data/scenes";

#if defined(PANONAV_TEST_IMAGE_IO)
// The sample scenes are 512x256; the demo model takes 256x128: 2x2 means of the RGB bytes.
std::vector<std::vector<float>> sample_inputs(int w, int h, std::size_t count) {
  std::vector<std::vector<float>> out;
  auto scenes = eval::list_scenes(kScenes);
  EXPECT_TRUE(scenes.is_ok()) << scenes.status().to_string();
  if (!scenes.is_ok()) return out;
  eval::SceneImages images = eval::SceneImages::create(2 * w, 2 * h);
  for (std::size_t i = 0; i < std::min(count, scenes->size()); ++i) {
    const Status s = eval::read_scene_images((*scenes)[i], images);
    EXPECT_TRUE(s.is_ok()) << s.to_string();
    std::vector<float> in(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) {
          int sum = 0;
          for (int dy = 0; dy < 2; ++dy) {
            for (int dx = 0; dx < 2; ++dx) {
              sum += images.rgb[(static_cast<std::size_t>(2 * y + dy) * (2 * w) + 2 * x + dx) * 3 +
                                static_cast<std::size_t>(c)];
            }
          }
          in[(static_cast<std::size_t>(y) * w + x) * 3 + static_cast<std::size_t>(c)] =
              static_cast<float>(sum) / (4.0f * 255.0f);
        }
      }
    }
    out.push_back(std::move(in));
  }
  return out;
}
#endif

// Inputs for the checks that hold for any input (same bits for every thread count, the
// calibration graph against the fp32 graph): the sample scenes where the build reads PNG, else
// (the aarch64 cross build has no image I/O) smooth synthetic panoramas with some edges.
std::vector<std::vector<float>> any_inputs(int w, int h, std::size_t count) {
#if defined(PANONAV_TEST_IMAGE_IO)
  return sample_inputs(w, h, count);
#else
  std::vector<std::vector<float>> out;
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<float> in(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) {
          const float u = static_cast<float>(x) / static_cast<float>(w);
          const float v = static_cast<float>(y) / static_cast<float>(h);
          const float wave = 0.5f + 0.4f * std::sin(6.2831853f * (u * static_cast<float>(c + 1) +
                                                                  0.3f * static_cast<float>(i)));
          const float edge = (x / 16 + y / 16 + static_cast<int>(i)) % 3 == 0 ? 0.2f : 0.0f;
          in[(static_cast<std::size_t>(y) * w + x) * 3 + static_cast<std::size_t>(c)] =
              std::clamp(wave * (1.0f - 0.5f * v) + edge, 0.0f, 1.0f);
        }
      }
    }
    out.push_back(std::move(in));
  }
  return out;
#endif
}

struct Outputs {
  std::vector<float> depth, logits;
  std::vector<std::uint8_t> labels;
};

Outputs run_once(Engine& e, const std::vector<float>& in) {
  InferenceOutputs o;
  const Status s = e.run(in.data(), 0, &o);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  const std::size_t n = static_cast<std::size_t>(o.height) * o.width;
  return Outputs{std::vector<float>(o.depth, o.depth + n),
                 std::vector<float>(o.logits, o.logits + n * o.classes),
                 std::vector<std::uint8_t>(o.labels, o.labels + n)};
}

TEST(Int8Engine, LoadsAndReportsPrecision) {
  auto model = Model::load(kInt8);
  ASSERT_TRUE(model.is_ok()) << model.status().to_string();
  EXPECT_TRUE(model->config().is_int8());
  EXPECT_EQ(model->config().quantisation.spectral, SpectralPrecision::kFloat);
  auto engine = Engine::create(*model);
  ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
  EXPECT_STREQ(engine->precision(), "int8");
}

#if defined(PANONAV_TEST_IMAGE_IO)  // real scenes: needs PNG reading
struct Agreement {
  double labels = 0.0;     // fraction of pixels with the same label
  double depth_rel = 0.0;  // mean of |int8 - fp32| / max(fp32, 0.1 m)
};

Agreement int8_against_fp32(const std::string& fp32_path, const std::string& int8_path) {
  auto m32 = Model::load(fp32_path);
  auto m8 = Model::load(int8_path);
  EXPECT_TRUE(m32.is_ok() && m8.is_ok()) << fp32_path << ", " << int8_path;
  if (!m32.is_ok() || !m8.is_ok()) return {};
  EXPECT_TRUE(m8->config().is_int8()) << int8_path;
  EXPECT_EQ(m8->config().input_w, m32->config().input_w);
  EXPECT_EQ(m8->config().input_h, m32->config().input_h);
  auto e32 = Engine::create(*m32);
  auto e8 = Engine::create(*m8);
  EXPECT_TRUE(e32.is_ok() && e8.is_ok());
  if (!e32.is_ok() || !e8.is_ok()) return {};
  const FredsnetConfig& cfg = m32->config();
  const auto inputs = sample_inputs(cfg.input_w, cfg.input_h, 8);
  EXPECT_EQ(inputs.size(), 8u);
  std::uint64_t agree = 0, pixels = 0;
  double rel = 0.0;
  for (const auto& in : inputs) {
    const Outputs a = run_once(*e32, in);
    const Outputs b = run_once(*e8, in);
    for (std::size_t i = 0; i < a.labels.size(); ++i) {
      agree += a.labels[i] == b.labels[i];
      rel += std::fabs(b.depth[i] - a.depth[i]) / std::max(a.depth[i], 0.1f);
    }
    pixels += a.labels.size();
  }
  if (pixels == 0) return {};
  Agreement r{static_cast<double>(agree) / static_cast<double>(pixels),
              rel / static_cast<double>(pixels)};
  std::printf("[ int8 vs fp32 ] %s: labels agree %.2f %%, depth mean relative difference %.2f %%\n",
              int8_path.c_str(), 100.0 * r.labels, 100.0 * r.depth_rel);
  return r;
}

// Tolerances measured on the 8 sample scenes with margin: the int8 model's labels agree with
// fp32's on >= 98.5 % of pixels (measured 99.4 %) and its depth is within 6 % mean relative
// difference (measured 2.6 %).
TEST(Int8Engine, CloseToFp32OnSampleScenes) {
  const Agreement a = int8_against_fp32(kFp32, kInt8);
  EXPECT_GE(a.labels, 0.985);
  EXPECT_LE(a.depth_rel, 0.06);
}

// The shipped pair (models/): the int8 file the main job runs must stay the quantisation of
// the shipped fp32 weights, so that retraining one without re-quantising shows here. Measured
// 98.69 % and 5.77 %: further from fp32 than the pinned pair, because its 99.9 % quantile
// ranges clip activation tails that the averaged extremes kept (held-out accuracy against the
// ground truth is the same or better: docs/QUANTISATION.md).
TEST(Int8Engine, ShippedDemoInt8CloseToShippedFp32) {
  const std::string dir = std::string(PANONAV_SOURCE_DIR) + "/models/";
  const Agreement a =
      int8_against_fp32(dir + "demo-lite.safetensors", dir + "demo-lite-int8.safetensors");
  EXPECT_GE(a.labels, 0.975);
  EXPECT_LE(a.depth_rel, 0.08);
}
#endif

TEST(Int8Engine, SameBitsForOneToFourThreadsAndNoAllocationsPerFrame) {
  auto model = Model::load(kInt8);
  ASSERT_TRUE(model.is_ok());
  const FredsnetConfig& cfg = model->config();
  const auto inputs = any_inputs(cfg.input_w, cfg.input_h, 1);
  ASSERT_EQ(inputs.size(), 1u);
  Outputs first;
  for (int threads = 1; threads <= 4; ++threads) {
    EngineOptions opt;
    opt.threads = threads;
    auto engine = Engine::create(*model, opt);
    ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
    InferenceOutputs o;
    ASSERT_TRUE(engine->run(inputs[0].data(), 0, &o).is_ok());
    const std::uint64_t before = testing::allocation_count();
    ASSERT_TRUE(engine->run(inputs[0].data(), 0, &o).is_ok());
    ASSERT_TRUE(engine->run(inputs[0].data(), 0, &o).is_ok());
    EXPECT_EQ(testing::allocation_count() - before, 0u) << threads << " threads";
    const Outputs out = run_once(*engine, inputs[0]);
    if (threads == 1) {
      first = out;
      continue;
    }
    EXPECT_EQ(0, std::memcmp(out.depth.data(), first.depth.data(), out.depth.size() * 4))
        << threads << " threads";
    EXPECT_EQ(0, std::memcmp(out.logits.data(), first.logits.data(), out.logits.size() * 4))
        << threads << " threads";
    EXPECT_EQ(out.labels, first.labels) << threads << " threads";
  }
}

// The calibration graph computes the fp32 network (so its ranges are the fp32 model's): same
// outputs as the fused graph to float rounding.
TEST(Int8Engine, CalibrationGraphMatchesFp32Graph) {
  auto model = Model::load(kFp32);
  ASSERT_TRUE(model.is_ok());
  auto fused = Engine::create(*model);
  auto calib = nn::create_calibration_engine(*model);
  ASSERT_TRUE(fused.is_ok() && calib.is_ok()) << calib.status().to_string();
  EXPECT_STREQ(calib->precision(), "fp32-calibration");
  const FredsnetConfig& cfg = model->config();
  const auto inputs = any_inputs(cfg.input_w, cfg.input_h, 2);
  for (const auto& in : inputs) {
    const Outputs a = run_once(*fused, in);
    const Outputs b = run_once(*calib, in);
    const auto [lo, hi] = std::minmax_element(a.depth.begin(), a.depth.end());
    float err = 0.0f;
    for (std::size_t i = 0; i < a.depth.size(); ++i) {
      err = std::max(err, std::fabs(a.depth[i] - b.depth[i]));
    }
    EXPECT_LE(err, 1e-4f * (*hi - *lo));
    std::size_t agree = 0;
    for (std::size_t i = 0; i < a.labels.size(); ++i) agree += a.labels[i] == b.labels[i];
    EXPECT_GE(static_cast<double>(agree) / static_cast<double>(a.labels.size()), 0.999);
  }
  // One range per int8 tensor, each over the frames run; the input's covers normalised RGB.
  ASSERT_FALSE(nn::activation_ranges(*calib).empty());
  const ActivationRange& in = nn::activation_ranges(*calib).front();
  EXPECT_EQ(in.name, "input");
  EXPECT_EQ(in.frames, 2u);
  EXPECT_LT(in.min, 0.0);
  EXPECT_GT(in.max, 1.0);
  EXPECT_FALSE(nn::quantised_convs(*calib).empty());
}

// engine.hpp's promise holds from the first frame, for every precision: whatever run() needs
// (calibration's statistics and selection scratch included) is allocated by create().
TEST(Int8Engine, FirstRunAllocatesNothing) {
  for (const bool calibrate : {false, true}) {
    for (const std::string* path : {&kFp32, &kInt8}) {
      if (calibrate && path == &kInt8) continue;  // calibration runs fp32 models only
      auto model = Model::load(*path);
      ASSERT_TRUE(model.is_ok()) << *path;
      EngineOptions opt;
      opt.threads = 2;
      auto engine =
          calibrate ? nn::create_calibration_engine(*model, opt) : Engine::create(*model, opt);
      ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
      const FredsnetConfig& cfg = model->config();
      const auto inputs = any_inputs(cfg.input_w, cfg.input_h, 1);
      InferenceOutputs o;
      const std::uint64_t before = testing::allocation_count();
      ASSERT_TRUE(engine->run(inputs[0].data(), 0, &o).is_ok());
      EXPECT_EQ(testing::allocation_count() - before, 0u)
          << engine->precision() << " engine of " << *path;
    }
  }
}

// ---- loader refusals: the int8 file with its metadata edited ----

std::vector<std::byte> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  std::memcpy(out.data(), raw.data(), raw.size());
  return out;
}

// Replaces the first `from` in the header by `to` and fixes the header length.
std::vector<std::byte> edit_header(const std::vector<std::byte>& file, const std::string& from,
                                   const std::string& to) {
  std::uint64_t n = 0;
  std::memcpy(&n, file.data(), 8);
  std::string header(reinterpret_cast<const char*>(file.data()) + 8, n);
  const std::size_t at = header.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return file;
  header.replace(at, from.size(), to);
  while (header.size() % 8 != 0) header += ' ';
  std::vector<std::byte> out(8 + header.size() + (file.size() - 8 - n));
  const std::uint64_t m = header.size();
  std::memcpy(out.data(), &m, 8);
  std::memcpy(out.data() + 8, header.data(), header.size());
  std::memcpy(out.data() + 8 + header.size(), file.data() + 8 + n, file.size() - 8 - n);
  return out;
}

// The file with activation `key`'s scale replaced by the JSON text `value`.
std::vector<std::byte> with_scale(const std::vector<std::byte>& file, const std::string& key,
                                  const std::string& value) {
  std::uint64_t n = 0;
  std::memcpy(&n, file.data(), 8);
  const std::string header(reinterpret_cast<const char*>(file.data()) + 8, n);
  const std::string entry = "\\\"" + key + "\\\": {\\\"scale\\\": ";
  const std::size_t at = header.find(entry);
  EXPECT_NE(at, std::string::npos) << entry;
  if (at == std::string::npos) return file;
  const std::size_t comma = header.find(',', at + entry.size());
  return edit_header(file, header.substr(at, comma - at), entry + value);
}

// The error of loading and building the edited file ("" if both succeed).
std::string load_error(const std::vector<std::byte>& bytes) {
  auto model = Model::from_bytes(bytes, "edited.safetensors");
  if (!model.is_ok()) return model.status().to_string();
  auto engine = Engine::create(*model);
  return engine.is_ok() ? std::string() : engine.status().to_string();
}

// The metadata is a JSON string inside the header JSON: its quotes are escaped.
std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"') out += '\\';
    out += c;
  }
  return out;
}

TEST(Int8Loader, RefusesBadQuantisationMetadata) {
  const std::vector<std::byte> file = read_file(kInt8);
  ASSERT_FALSE(file.empty());
  ASSERT_EQ(load_error(file), "");
  const std::string key = "Encoder.FB1.block.0.conv_gg.a";
  const std::string entry = esc("\"" + key + "\": {\"scale\": ");

  // A missing entry: renamed away, so it is also an unknown one; the engine names the first
  // tensor it cannot find.
  std::string e = load_error(edit_header(file, entry, esc("\"no.such.tensor\": {\"scale\": ")));
  EXPECT_NE(e.find(key), std::string::npos) << e;
  EXPECT_NE(e.find("no entry"), std::string::npos) << e;

  // An unknown extra entry.
  e = load_error(edit_header(file, esc("\"activations\": {"),
                             esc("\"activations\": {\"bogus\": {\"scale\": 1.0, \"zero_point\": "
                                 "0}, ")));
  EXPECT_NE(e.find("bogus"), std::string::npos) << e;

  // Bad scales (zero, negative, not a number, zero as a float32), and a scale so small that the
  // requantisation factor of the convolution producing the tensor is >= 1.
  for (const std::string bad : {"0.0", "-0.5", "\"x\"", "1e-60"}) {
    e = load_error(with_scale(file, key, esc(bad)));
    EXPECT_NE(e.find(key), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("scale"), std::string::npos) << bad << ": " << e;
  }
  e = load_error(with_scale(file, key, "1e-12"));
  EXPECT_NE(e.find(key), std::string::npos) << e;
  EXPECT_NE(e.find("conv_gg.inConv"), std::string::npos) << e;
  // The spectral path must be one this engine runs: with "int" the file would need int8
  // spectral convolutions, which the loader asks for by name.
  e = load_error(edit_header(file, esc("\"spectral\": \"float\""), esc("\"spectral\": \"int\"")));
  EXPECT_NE(e.find("midConv.0.qweight"), std::string::npos) << e;
  // The depth head: "float" (the fixture) or "int8" both build; anything else is refused.
  {
    const std::vector<std::byte> all8 =
        edit_header(file, esc("\"depth_head\": \"float\""), esc("\"depth_head\": \"int8\""));
    auto model = Model::from_bytes(all8, "all8.safetensors");
    ASSERT_TRUE(model.is_ok()) << model.status().to_string();
    EXPECT_EQ(model->config().quantisation.depth_head, DepthHeadPrecision::kInt8);
    auto engine = Engine::create(*model);
    ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
    e = load_error(
        edit_header(file, esc("\"depth_head\": \"float\""), esc("\"depth_head\": \"fp16\"")));
    EXPECT_NE(e.find("depth_head"), std::string::npos) << e;
  }
  // precision int8 without the document.
  e = load_error(edit_header(file, esc("\"quantisation\":"), esc("\"quantisationX\":")));
  EXPECT_NE(e.find("quantisation"), std::string::npos) << e;
}

}  // namespace
}  // namespace panonav
