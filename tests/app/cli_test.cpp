// SPDX-License-Identifier: Apache-2.0
// The panonav program as a user runs it: `infer` writes every promised file with the promised
// shapes and consistent contents, `bench --json` prints the promised keys, `inspect` reports
// what the file and Engine::plan say, every command's help lists every option its parser
// accepts, and bad input gets a clear message and a non-zero exit.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "app/cli_harness.hpp"
#include "app/command_specs.hpp"
#include "codecs/image_file.hpp"
#include "common/npy.hpp"
#include "common/run_command.hpp"
#include "model/json.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"
#include "vision/colormap.hpp"

namespace panonav {
namespace {

using cli_test::kBin;
using cli_test::kImage;
using cli_test::kModel;
using cli_test::Outcome;
using cli_test::run;

std::string temp_dir(const std::string& name) {
  return cli_test::temp_dir("panonav_cli_test_", name);
}

TEST(Cli, InferWritesConsistentOutputs) {
  const std::string dir = temp_dir("infer");
  const Outcome r = run("infer " + kModel + " " + kImage + " --out " + dir + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("512x256 -> 128x64"), std::string::npos) << r.out;

  auto depth = testing::read_npy<float>(dir + "/depth.npy");
  auto logits = testing::read_npy<float>(dir + "/logits.npy");
  ASSERT_TRUE(depth.is_ok() && logits.is_ok());
  EXPECT_EQ(depth->shape, (std::vector<std::size_t>{64, 128}));
  EXPECT_EQ(logits->shape, (std::vector<std::size_t>{14, 64, 128}));
  for (float d : depth->data) ASSERT_GE(d, 0.0f);

  auto labels = codecs::read_image_file(dir + "/labels.png");
  auto semantic = codecs::read_image_file(dir + "/semantic.png");
  auto depth_png = codecs::read_image_file(dir + "/depth.png");
  ASSERT_TRUE(labels.is_ok() && semantic.is_ok() && depth_png.is_ok());
  ASSERT_EQ(labels->width(), 128);
  ASSERT_EQ(labels->height(), 64);
  EXPECT_EQ(depth_png->width(), 128);
  // labels.png is the first maximum over the C x H x W logits, and semantic.png its colours.
  const auto palette = vision::fredsnet_palette();
  for (std::size_t p = 0; p < 64 * 128; ++p) {
    std::size_t best = 0;
    for (std::size_t c = 1; c < 14; ++c) {
      if (logits->data[c * 64 * 128 + p] > logits->data[best * 64 * 128 + p]) best = c;
    }
    const std::uint8_t* px = labels->data() + 3 * p;  // grey decoded to RGB
    ASSERT_EQ(px[0], best) << "pixel " << p;
    const std::uint8_t* rgb = semantic->data() + 3 * p;
    ASSERT_EQ(rgb[0], palette[best].r);
    ASSERT_EQ(rgb[1], palette[best].g);
    ASSERT_EQ(rgb[2], palette[best].b);
  }
}

TEST(Cli, BenchJsonHasThePromisedKeys) {
  const Outcome r = run("bench " + kModel + " --frames 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"ms_per_frame\"", "\"gmac_per_frame\"", "\"arena_bytes\"",
                          "\"arena_lower_bound_bytes\"", "\"precision\": \"fp32\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing from " << r.out;
  }
}

TEST(Cli, BadInputsNameWhatIsWrong) {
  Outcome r = run("infer /nonexistent/model.safetensors " + kImage + " --out /tmp/x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/model.safetensors"), std::string::npos) << r.out;

  r = run("infer " + kModel + " /nonexistent/frame.png --out /tmp/x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/frame.png"), std::string::npos) << r.out;

  r = run("infer " + kModel + " " + kImage + " --out /tmp/x --threads zero");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;

  r = run("bench " + kModel + " --bogus");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--bogus"), std::string::npos) << r.out;

  r = run("infer " + kModel);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("usage"), std::string::npos) << r.out;

  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
}

// ---- inspect -------------------------------------------------------------------------------

const std::string kDemo = std::string(PANONAV_SOURCE_DIR) + "/models/demo-lite.safetensors";
const std::string kDemoInt8 =
    std::string(PANONAV_SOURCE_DIR) + "/models/demo-lite-int8.safetensors";

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// stdout alone (a warning on stderr would make the JSON unparsable).
Outcome run_stdout(const std::string& args) {
  return testing::run_command("{ " + kBin + " " + args + " 2>/dev/null; }");
}

// What the file says, read here from the safetensors layout itself rather than by Model::load.
struct FileFacts {
  std::uint64_t parameters = 0;
  std::size_t tensors = 0;
  json::Value config;  // the "panonav" metadata document
  bool has_provenance = false;
  json::Value provenance;  // "panonav.provenance", parsed
};

FileFacts read_facts(const std::string& path) {
  FileFacts f;
  const std::string file = slurp(path);
  std::uint64_t n = 0;
  EXPECT_GE(file.size(), 8u) << path;
  if (file.size() < 8) return f;
  std::memcpy(&n, file.data(), 8);
  auto header = json::parse(std::string_view(file).substr(8, n));
  EXPECT_TRUE(header.is_ok()) << path << ": " << header.status().to_string();
  if (!header) return f;
  for (const json::Member& m : header->members()) {
    if (m.key == "__metadata__") {
      for (const json::Member& e : m.value.members()) {
        auto doc = json::parse(e.value.text());
        if (e.key == "panonav") {
          EXPECT_TRUE(doc.is_ok()) << e.value.text();
          if (doc) f.config = *doc;
        } else if (e.key == "panonav.provenance" && doc) {
          f.has_provenance = true;
          f.provenance = *doc;
        }
      }
      continue;
    }
    std::uint64_t count = 1;
    for (const json::Value& d : m.value.find("shape")->items()) {
      count *= static_cast<std::uint64_t>(d.as_int64().value_or(0));
    }
    f.parameters += count;
    ++f.tensors;
  }
  return f;
}

Engine::Plan plan_of(const std::string& path, int threads, const std::string& isa) {
  auto model = Model::load(path);
  EXPECT_TRUE(model.is_ok()) << model.status().to_string();
  if (!model) return {};
  EngineOptions o;
  o.threads = threads;
  if (!isa.empty()) o.isa = *parse_isa(isa);
  auto p = Engine::plan(model->config(), o);
  EXPECT_TRUE(p.is_ok()) << p.status().to_string();
  return p ? *p : Engine::Plan{};
}

std::vector<std::string> texts(const json::Value* array) {
  std::vector<std::string> out;
  if (array == nullptr) return out;
  for (const json::Value& v : array->items()) out.push_back(v.text());
  return out;
}

std::string text_of(const json::Value& doc, const char* key) {
  const json::Value* v = doc.find(key);
  return v == nullptr ? std::string("<missing ") + std::string(key) + ">" : v->text();
}

std::uint64_t uint_of(const json::Value& doc, const char* key) {
  const json::Value* v = doc.find(key);
  return v == nullptr ? ~std::uint64_t{0} : static_cast<std::uint64_t>(v->as_int64().value_or(-1));
}

void expect_json_matches_file(const std::string& path, int threads, const std::string& isa) {
  SCOPED_TRACE(path);
  std::string args = "inspect " + path + " --json --threads " + std::to_string(threads);
  if (!isa.empty()) args += " --isa=" + isa;
  const Outcome r = run_stdout(args);
  ASSERT_EQ(r.code, 0) << r.out;
  auto doc = json::parse(r.out);
  ASSERT_TRUE(doc.is_ok()) << doc.status().to_string() << "\n" << r.out;
  const FileFacts f = read_facts(path);
  EXPECT_EQ(uint_of(*doc, "parameters"), f.parameters);
  EXPECT_EQ(uint_of(*doc, "tensors"), f.tensors);
  EXPECT_EQ(uint_of(*doc, "file_bytes"), std::filesystem::file_size(path));
  for (const char* key : {"precision", "backbone", "stem_width", "latent", "head_width", "input_h",
                          "input_w", "num_classes"}) {
    EXPECT_EQ(text_of(*doc, key), text_of(f.config, key)) << key;
  }
  for (const char* key : {"stage_planes", "decoder_tail", "class_names"}) {
    EXPECT_EQ(texts(doc->find(key)), texts(f.config.find(key))) << key;
  }
  // f_i = stage_planes[i] * 4 for ResNet-50's bottleneck, else * 1 (MODEL_FORMAT.md).
  const int e = text_of(f.config, "backbone") == "resnet50" ? 4 : 1;
  std::vector<std::string> widths;
  for (const std::string& p : texts(f.config.find("stage_planes"))) {
    widths.push_back(std::to_string(std::stoi(p) * e));
  }
  EXPECT_EQ(texts(doc->find("feature_widths")), widths);
  const json::Value* q = doc->find("quantisation");
  ASSERT_NE(q, nullptr);
  if (text_of(f.config, "precision") == "int8") {
    const json::Value& fq = *f.config.find("quantisation");
    EXPECT_EQ(text_of(*q, "spectral"), text_of(fq, "spectral"));
    EXPECT_EQ(text_of(*q, "depth_head"),
              fq.find("depth_head") != nullptr ? text_of(fq, "depth_head") : "int8");
  } else {
    EXPECT_TRUE(q->is_null());
  }
  const Engine::Plan plan = plan_of(path, threads, isa);
  EXPECT_EQ(uint_of(*doc, "macs_per_frame"), plan.macs_per_frame);
  EXPECT_EQ(uint_of(*doc, "arena_bytes"), plan.memory.arena_bytes);
  EXPECT_EQ(uint_of(*doc, "arena_lower_bound_bytes"), plan.memory.arena_lower_bound_bytes);
  EXPECT_EQ(uint_of(*doc, "weight_bytes"), plan.memory.weight_bytes);
  EXPECT_EQ(uint_of(*doc, "threads"), static_cast<std::uint64_t>(threads));
  const json::Value* prov = doc->find("provenance");
  ASSERT_NE(prov, nullptr);
  if (f.has_provenance) {
    ASSERT_TRUE(prov->is_object());
    ASSERT_EQ(prov->members().size(), f.provenance.members().size());
    for (std::size_t i = 0; i < prov->members().size(); ++i) {
      EXPECT_EQ(prov->members()[i].key, f.provenance.members()[i].key);
      EXPECT_EQ(prov->members()[i].value.kind(), f.provenance.members()[i].value.kind());
      EXPECT_EQ(prov->members()[i].value.text(), f.provenance.members()[i].value.text());
    }
  } else {
    EXPECT_TRUE(prov->is_null());
  }
}

TEST(Cli, InspectJsonHasTheFilesFiguresAndPlan) {
  for (const std::string& path : {kDemo, kDemoInt8}) {
    expect_json_matches_file(path, 1, "");
    expect_json_matches_file(path, 2, "scalar");
  }
}

TEST(Cli, InspectPrintsTheSameFigures) {
  for (const std::string& path : {kDemo, kDemoInt8}) {
    SCOPED_TRACE(path);
    const Outcome r = run("inspect " + path);
    ASSERT_EQ(r.code, 0) << r.out;
    const FileFacts f = read_facts(path);
    const Engine::Plan plan = plan_of(path, 1, "");
    const std::string precision = text_of(f.config, "precision");
    for (const std::string& want :
         {std::to_string(f.parameters) + " parameters", std::to_string(f.tensors) + " tensors",
          std::to_string(std::filesystem::file_size(path)) + " bytes",
          "precision       " + precision + "\n",
          std::string("backbone        ") + text_of(f.config, "backbone") + "\n",
          std::string("input           ") + text_of(f.config, "input_h") + std::string(" x ") +
              text_of(f.config, "input_w"),
          std::string("MACs per frame  ") + std::to_string(plan.macs_per_frame),
          std::string("arena           ") + std::to_string(plan.memory.arena_bytes) + " bytes",
          std::string("weights         ") + std::to_string(plan.memory.weight_bytes) + " bytes"}) {
      EXPECT_NE(r.out.find(want), std::string::npos) << want << " missing from\n" << r.out;
    }
    EXPECT_EQ(r.out.find("spectral") != std::string::npos, precision == "int8") << r.out;
    const std::vector<std::string> names = texts(f.config.find("class_names"));
    ASSERT_FALSE(names.empty());
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string line = std::string(" ") + std::to_string(i) + "  " + names[i] + "\n";
      EXPECT_NE(r.out.find(line), std::string::npos) << line << " missing from\n" << r.out;
    }
    if (f.has_provenance) {
      for (const json::Member& m : f.provenance.members()) {
        EXPECT_NE(r.out.find("  " + m.key + " "), std::string::npos) << m.key;
        if (m.value.is_string()) {
          EXPECT_NE(r.out.find(m.value.text()), std::string::npos) << m.key;
        }
      }
    }
  }
}

// The header written back (numbers exactly as read), for files with edited metadata.
std::string write_json(const json::Value& v) {
  switch (v.kind()) {
    case json::Kind::kNull:
      return "null";
    case json::Kind::kBool:
      return v.as_bool() ? "true" : "false";
    case json::Kind::kNumber:
      return v.text();
    case json::Kind::kString: {
      std::string out = "\"";
      for (const char c : v.text()) {
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
          continue;
        }
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
    case json::Kind::kArray: {
      std::string out = "[";
      for (const json::Value& item : v.items())
        out += std::string(out.size() > 1 ? "," : "") + write_json(item);
      return out + "]";
    }
    case json::Kind::kObject: {
      std::string out = "{";
      for (const json::Member& m : v.members()) {
        out += std::string(out.size() > 1 ? "," : "") +
               write_json(json::Value::make_string(m.key, 0)) + ":" + write_json(m.value);
      }
      return out + "}";
    }
  }
  return "null";
}

// A copy of the int8 demo model whose "panonav.provenance" entry is `provenance`.
std::string with_provenance(const std::string& name, const std::string& provenance) {
  const std::string file = slurp(kDemoInt8);
  std::uint64_t n = 0;
  std::memcpy(&n, file.data(), 8);
  auto header = json::parse(std::string_view(file).substr(8, n));
  EXPECT_TRUE(header.is_ok());
  if (!header) return "";
  std::vector<json::Member> members;
  for (const json::Member& m : header->members()) {
    if (m.key != "__metadata__") {
      members.push_back(m);
      continue;
    }
    std::vector<json::Member> meta;
    for (const json::Member& e : m.value.members()) {
      if (e.key != "panonav.provenance") meta.push_back(e);
    }
    meta.push_back({"panonav.provenance", 0, json::Value::make_string(provenance, 0)});
    members.push_back({m.key, 0, json::Value::make_object(std::move(meta), 0)});
  }
  std::string text = write_json(json::Value::make_object(std::move(members), 0));
  text.append((8 - text.size() % 8) % 8, ' ');  // the data block stays 8-byte aligned
  const std::uint64_t m = text.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &m, 8);
  out += text + file.substr(8 + n);
  const std::string path = temp_dir("prov_" + name) + ".safetensors";
  std::ofstream(path, std::ios::binary) << out;
  return path;
}

TEST(Cli, InspectShowsEveryProvenanceEntry) {
  const std::string path = with_provenance(
      "ok", R"({"source": "unit test", "figures": {"mre": 0.097, "runs": [1, 2]}, "count": 3})");
  const Outcome r = run("inspect " + path);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* want :
       {"provenance\n", "  source        unit test\n",
        "  figures       {\"mre\": 0.097, \"runs\": [1, 2]}\n", "  count         3\n"}) {
    EXPECT_NE(r.out.find(want), std::string::npos) << want << " missing from\n" << r.out;
  }
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  const Outcome j = run_stdout("inspect " + path + " --json");
  ASSERT_EQ(j.code, 0) << j.out;
  auto doc = json::parse(j.out);
  ASSERT_TRUE(doc.is_ok()) << j.out;
  const json::Value* prov = doc->find("provenance");
  ASSERT_TRUE(prov != nullptr && prov->is_object()) << j.out;
  EXPECT_EQ(text_of(*prov, "source"), "unit test");
  EXPECT_EQ(text_of(*prov->find("figures"), "mre"), "0.097");
  EXPECT_EQ(texts(prov->find("figures")->find("runs")), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(text_of(*prov, "count"), "3");
}

TEST(Cli, InspectWarnsOfUnreadableProvenanceButSucceeds) {
  for (const std::string& bad : {std::string("{not json"), std::string("[1, 2]")}) {
    SCOPED_TRACE(bad);
    const std::string path = with_provenance("bad", bad);
    const Outcome r = run("inspect " + path);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("warning: " + path + ": panonav.provenance"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" parameters"), std::string::npos) << r.out;
    const Outcome j = run_stdout("inspect " + path + " --json");
    ASSERT_EQ(j.code, 0) << j.out;
    auto doc = json::parse(j.out);
    ASSERT_TRUE(doc.is_ok()) << j.out;
    EXPECT_TRUE(doc->find("provenance")->is_null());
    EXPECT_NE(doc->find("provenance_warning"), nullptr) << j.out;
  }
}

TEST(Cli, InspectOfANonModelFileNamesIt) {
  const std::string readme = std::string(PANONAV_SOURCE_DIR) + "/README.md";
  Outcome r = run("inspect " + readme);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(readme), std::string::npos) << r.out;
  r = run("inspect /nonexistent/model.safetensors --json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/model.safetensors"), std::string::npos) << r.out;
}

// ---- version and help ----------------------------------------------------------------------

TEST(Cli, VersionIsTheProjectsAndNamesNoPath) {
  const Outcome r = run("--version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind(std::string("panonav ") + PANONAV_TEST_PROJECT_VERSION + "\n", 0), 0u)
      << r.out;
  for (const char* field :
       {"\ncompiler ", "\nbuild ", "\nfeatures ", "\nkernels ", "\nselected "}) {
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " missing from\n" << r.out;
  }
  EXPECT_EQ(r.out.find(PANONAV_SOURCE_DIR), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(std::filesystem::path(kBin).parent_path().string()), std::string::npos);
  EXPECT_EQ(run("version").out, r.out);
}

std::set<std::string> option_names(const app::CommandSpec& spec) {
  std::set<std::string> names;
  for (const app::OptionSpec& o : spec.options) names.emplace(o.name);
  return names;
}

TEST(Cli, EveryCommandsHelpListsEveryOptionItAccepts) {
  const Outcome overview = run("help");
  ASSERT_EQ(overview.code, 0) << overview.out;
  EXPECT_NE(overview.out.find("panonav help COMMAND"), std::string::npos) << overview.out;
  EXPECT_EQ(run("--help").out, overview.out);
  EXPECT_EQ(run("-h").out, overview.out);
  ASSERT_GE(app::command_specs().size(), 11u);
  for (const app::CommandSpec& spec : app::command_specs()) {
    const std::string name(spec.name);
    SCOPED_TRACE(name);
    EXPECT_NE(overview.out.find("\n  " + name + " "), std::string::npos) << overview.out;
    const Outcome help = run(name + " --help");
    ASSERT_EQ(help.code, 0) << help.out;
    EXPECT_EQ(help.out.rfind("usage: panonav " + name, 0), 0u) << help.out;
    for (const app::OptionSpec& o : spec.options) {
      const std::string row = std::string("\n  --") + std::string(o.name) + " ";
      EXPECT_NE(help.out.find(row), std::string::npos) << row << " missing from\n" << help.out;
    }
    EXPECT_EQ(run(name + " -h").out, help.out);
    EXPECT_EQ(run("help " + name).out, help.out);
  }
}

// Written by hand from each command's use of its options, so that dropping one from the table
// (or from the help) fails here too.
TEST(Cli, HelpListsTheOptionsTheCommandsUse) {
  const std::pair<std::string, std::set<std::string>> expected[] = {
      {"infer", {"out", "threads", "isa", "resize", "cloud", "cloud-colors", "config"}},
      {"bench", {"threads", "frames", "isa", "peak", "json"}},
      {"eval", {"json", "threads", "limit", "sectors-config", "isa", "truth"}},
      {"inspect", {"json", "threads", "isa"}},
      {"record", {"device", "frames", "out", "format", "width", "height", "buffers"}},
      {"replay", {"model", "frames", "out", "threads", "config", "cloud", "cloud-colors"}},
      {"sectors", {"config", "json", "plot"}},
      {"mask",
       {"out", "frames", "painted", "size", "threshold", "open", "close", "every", "limit", "color",
        "tolerance"}},
      {"calibrate", {"out", "limit", "threads", "resize"}},
      {"run", {"config", "check"}},
  };
  for (const auto& [name, options] : expected) {
    SCOPED_TRACE(name);
    const app::CommandSpec* spec = app::find_command_spec(name);
    ASSERT_NE(spec, nullptr);
    EXPECT_EQ(option_names(*spec), options);
    const Outcome help = run("help " + name);
    ASSERT_EQ(help.code, 0) << help.out;
    for (const std::string& o : options) {
      EXPECT_NE(help.out.find("\n  --" + o + " "), std::string::npos) << o << "\n" << help.out;
    }
  }
  EXPECT_NE(run("help infer").out.find("bicubic|bilinear|area"), std::string::npos);
}

TEST(Cli, TheHelpedOptionsAreAccepted) {
  const std::string dir = temp_dir("infer_opts");
  Outcome r = run("infer " + kDemoInt8 + " " + kImage + " --out=" + dir +
                  " --resize area --isa scalar --threads=2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("scalar"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/depth.npy"));
  r = run_stdout("bench " + kDemoInt8 + " --frames=1 --peak --isa scalar --threads 1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto doc = json::parse(r.out);
  ASSERT_TRUE(doc.is_ok()) << r.out;
  EXPECT_EQ(text_of(*doc, "frames"), "1");
  EXPECT_EQ(text_of(*doc, "isa"), "scalar");
  EXPECT_NE(doc->find("peak_gmac_per_s"), nullptr) << r.out;
}

TEST(Cli, HelpOfAnUnknownCommandIsAnError) {
  Outcome r = run("help frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
  r = run("frobnicate --help");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos) << r.out;
}

TEST(Cli, OptionSpellingsAndRepeats) {
  Outcome r = run("bench " + kDemoInt8 + " --frames 1 --frames 2");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--frames is given more than once"), std::string::npos) << r.out;
  r = run("bench " + kDemoInt8 + " --frames=1 --json --json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--json is given more than once"), std::string::npos) << r.out;
  r = run("bench " + kDemoInt8 + " --json=yes");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--json takes no value"), std::string::npos) << r.out;
  r = run("bench " + kDemoInt8 + " --frames=");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--frames needs a value"), std::string::npos) << r.out;
  r = run("bench " + kDemoInt8 + " --frames=0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--frames must be an integer in 1..100000, got '0'"), std::string::npos)
      << r.out;
  r = run("inspect " + kDemoInt8 + " " + kDemo);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("usage: panonav inspect MODEL"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace panonav
