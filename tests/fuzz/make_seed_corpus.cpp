// SPDX-License-Identifier: Apache-2.0
// Writes the fuzzers' seed corpus: `make_seed_corpus <dir>` fills <dir>/safetensors and
// <dir>/json. The committed tests/fuzz/corpus/ was made by this program; rerun it when the
// format changes. Seeds are small valid files and near misses, so that mutation starts
// next to every check rather than at the first one.
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "model/safetensors_builder.hpp"

namespace {

using panonav::testing::ConfigJson;
using panonav::testing::SafetensorsBuilder;

// The smallest valid network: every width 4, one class, 32 x 32.
panonav::FredsnetConfig smallest() {
  panonav::FredsnetConfig c;
  c.backbone = panonav::Backbone::kResNet18;
  c.stem_width = 4;
  c.stage_planes = {4, 4, 4, 4};
  c.latent = 4;
  c.decoder_tail = {4, 4};
  c.head_width = 4;
  c.num_classes = 1;
  c.input_h = 32;
  c.input_w = 32;
  c.class_names = {"floor"};
  return c;
}

bool write(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

bool write_text(const std::filesystem::path& path, const std::string& text) {
  return write(
      path, std::vector<std::byte>(reinterpret_cast<const std::byte*>(text.data()),
                                   reinterpret_cast<const std::byte*>(text.data()) + text.size()));
}

// Three tensors of different dtypes and a valid configuration: a good container that is
// not a model (the loader reaches the tensor comparison).
SafetensorsBuilder small_container() {
  std::mt19937 rng(1);
  SafetensorsBuilder b;
  b.metadata("panonav", ConfigJson(smallest()).str());
  b.add_f32("feature_extractor.encoder.conv1.weight", {4, 3, 7, 7}, rng);
  b.add({"steps", "I64", {2}, panonav::testing::random_bytes(16, rng)});
  b.add({"mask", "BOOL", {3}, panonav::testing::random_bytes(3, rng)});
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root(argv[1]);
  const std::filesystem::path st = root / "safetensors", js = root / "json";
  std::filesystem::create_directories(st);
  std::filesystem::create_directories(js);
  bool ok = true;

  const panonav::FredsnetConfig c = smallest();
  const SafetensorsBuilder model = panonav::testing::model_builder(c, 1);
  ok &= write(st / "valid_smallest_model.safetensors", model.build());
  std::vector<std::byte> cut = model.build();
  cut.resize(cut.size() - 3);
  ok &= write(st / "truncated_data.safetensors", cut);
  SafetensorsBuilder wrong_shape = model;
  wrong_shape.tensors()[0].shape = {4, 3, 49, 1};
  ok &= write(st / "wrong_shape.safetensors", wrong_shape.build());

  ok &= write(st / "container_ok.safetensors", small_container().build());
  SafetensorsBuilder overlap = small_container();
  overlap.raw_offsets["steps"] = "[0, 16]";
  ok &= write(st / "overlap.safetensors", overlap.build());
  SafetensorsBuilder dtype = small_container();
  dtype.tensors()[2].dtype = "U16";
  ok &= write(st / "unknown_dtype.safetensors", dtype.build());
  SafetensorsBuilder bad_config = small_container();
  bad_config.raw_metadata =
      "{\"panonav\": " + panonav::testing::json_quote(ConfigJson(c).set("head_width", "6").str()) +
      "}";
  ok &= write(st / "bad_config.safetensors", bad_config.build());
  SafetensorsBuilder no_meta;
  std::mt19937 rng(2);
  no_meta.add_f32("x", {2, 2}, rng);
  ok &= write(st / "no_metadata.safetensors", no_meta.build());
  SafetensorsBuilder long_header = no_meta;
  long_header.header_length = 1u << 20;
  ok &= write(st / "header_past_end.safetensors", long_header.build());
  ok &= write(st / "short.safetensors", std::vector<std::byte>(5, std::byte{0}));

  ok &= write_text(js / "config.json", ConfigJson(c).str());
  ok &= write_text(js / "config_published.json", ConfigJson([] {
                                                   panonav::FredsnetConfig p;
                                                   p.class_names =
                                                       panonav::testing::class_names(14);
                                                   return p;
                                                 }())
                                                     .str());
  ok &= write_text(js / "header.json", small_container().header_json());
  ok &= write_text(js / "escapes.json", R"(["\"\\\/\b\f\n\r\t", "\u00e9\u20AC\uD83D\uDE00", "caf)"
                                        "\xC3\xA9"
                                        R"(", "\u0000"])");
  ok &= write_text(js / "numbers.json",
                   "[0, -0, 1.5e-3, -9223372036854775808, 9223372036854775807, "
                   "9223372036854775808, 1E+2, 0.485]");
  ok &= write_text(js / "nested.json", R"({"a": [{"b": [[[], {}]], "c": null}], "d": true})");
  ok &= write_text(js / "duplicate.json", R"({"k": 1, "k": 2})");

  if (!ok) {
    std::fprintf(stderr, "could not write the corpus under %s\n", argv[1]);
    return 1;
  }
  return 0;
}
