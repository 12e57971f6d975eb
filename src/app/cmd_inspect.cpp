// SPDX-License-Identifier: Apache-2.0
// `panonav inspect MODEL [--json] [--threads N] [--isa NAME]`: what a model file holds and what
// running it costs, without packing its weights: the configuration (precision, widths, input,
// classes), the file's size and parameter count, MACs, arena and weight bytes as Engine::plan
// gives them for the given threads and ISA, and the file's provenance entries.
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "app/commands.hpp"
#include "app/json_text.hpp"
#include "kernels/dispatch.hpp"
#include "model/json.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

constexpr const char* kProvenanceKey = "panonav.provenance";

const char* backbone_name(Backbone b) {
  switch (b) {
    case Backbone::kResNet18:
      return "resnet18";
    case Backbone::kResNet34:
      return "resnet34";
    case Backbone::kResNet50:
      return "resnet50";
  }
  return "unknown";
}

struct Report {
  std::string path;
  std::uintmax_t file_bytes = 0;
  std::uint64_t parameters = 0;
  std::size_t tensors = 0;
  Engine::Plan plan;
  int threads = 1;
  std::string isa;
  std::optional<json::Value> provenance;  // a JSON object, if the file has a readable one
  std::string provenance_warning;         // why an entry that is present was not readable
};

// A provenance entry that is not a JSON object does not make the model unusable: inspect
// says what is wrong with it and shows everything else.
void read_provenance(const Model& model, Report& r) {
  const std::string* text = model.metadata(kProvenanceKey);
  if (text == nullptr) return;
  Result<json::Value> v = json::parse(*text);
  if (!v) {
    r.provenance_warning =
        std::string(kProvenanceKey) + " is not valid JSON: " + v.status().message();
  } else if (!v->is_object()) {
    r.provenance_warning =
        std::string(kProvenanceKey) + " is " + json::kind_name(v->kind()) + ", not a JSON object";
  } else {
    r.provenance = std::move(*v);
  }
}

Result<Report> make_report(const Model& model, const EngineOptions& opts) {
  Report r;
  r.path = model.source_name();
  std::error_code ec;
  r.file_bytes = std::filesystem::file_size(r.path, ec);
  if (ec) return io_error(r.path + ": cannot read its size: " + ec.message());
  for (const TensorInfo& t : model.tensors()) {
    r.parameters += static_cast<std::uint64_t>(t.element_count());
  }
  r.tensors = model.tensors().size();
  PANONAV_ASSIGN_OR_RETURN(r.plan, Engine::plan(model.config(), opts));
  r.threads = opts.threads;
  // The ISA Engine::plan resolved an unset choice to (nn::choose_isa: PANONAV_ISA, else the best).
  if (!opts.isa) {
    PANONAV_ASSIGN_OR_RETURN(kernels::Isa isa, kernels::selected_isa());
    r.isa = kernels::isa_name(isa);
  } else {
    r.isa = isa_name(*opts.isa);
  }
  read_provenance(model, r);
  return r;
}

template <std::size_t N>
std::string joined(const std::array<int, N>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) s += (i == 0 ? "" : sep) + std::to_string(v[i]);
  return s;
}

std::array<int, 4> feature_widths(const FredsnetConfig& c) {
  return {c.feature_width(0), c.feature_width(1), c.feature_width(2), c.feature_width(3)};
}

// Strings as their text, everything else (numbers, nested objects, arrays) as one-line JSON.
std::string plain(const json::Value& v) {
  return v.is_string() ? v.text() : json_one_line(v);
}

void print_text(const Report& r, const FredsnetConfig& c) {
  std::printf("model           %s\n", r.path.c_str());
  std::printf("file            %ju bytes, %zu tensors, %llu parameters\n", r.file_bytes, r.tensors,
              static_cast<unsigned long long>(r.parameters));
  std::printf("precision       %s\n", precision_name(c.precision));
  if (c.is_int8()) {
    std::printf("quantisation    spectral %s, depth_head %s, %zu activation entries\n",
                precision_name(c.quantisation.spectral), precision_name(c.quantisation.depth_head),
                c.quantisation.activations.size());
  }
  std::printf("backbone        %s\n", backbone_name(c.backbone));
  std::printf("stem width      %d\n", c.stem_width);
  std::printf("stage planes    %s\n", joined(c.stage_planes, " ").c_str());
  std::printf("features f1-f4  %s\n", joined(feature_widths(c), " ").c_str());
  std::printf("latent          %d\n", c.latent);
  std::printf("decoder tail    %s\n", joined(c.decoder_tail, " ").c_str());
  std::printf("head width      %d\n", c.head_width);
  std::printf("input           %d x %d (H x W)\n", c.input_h, c.input_w);
  std::printf("classes         %d\n", c.num_classes);
  for (std::size_t i = 0; i < c.class_names.size(); ++i) {
    std::printf("  %3zu  %s\n", i, c.class_names[i].c_str());
  }
  std::printf("MACs per frame  %llu (%.3f GMAC)\n",
              static_cast<unsigned long long>(r.plan.macs_per_frame),
              static_cast<double>(r.plan.macs_per_frame) * 1e-9);
  std::printf("arena           %zu bytes (lower bound %zu), for %d thread(s)\n",
              r.plan.memory.arena_bytes, r.plan.memory.arena_lower_bound_bytes, r.threads);
  std::printf("weights         %zu bytes packed for %s kernels\n", r.plan.memory.weight_bytes,
              r.isa.c_str());
  if (r.provenance) {
    std::printf("provenance\n");
    for (const json::Member& m : r.provenance->members()) {
      std::printf("  %-13s %s\n", m.key.c_str(), plain(m.value).c_str());
    }
  } else {
    std::printf("provenance      %s\n",
                r.provenance_warning.empty() ? "none" : "unreadable (see the warning)");
  }
}

void print_json(const Report& r, const FredsnetConfig& c) {
  std::printf("{\"file\": %s, \"file_bytes\": %ju, \"tensors\": %zu, \"parameters\": %llu, ",
              json_quote(r.path).c_str(), r.file_bytes, r.tensors,
              static_cast<unsigned long long>(r.parameters));
  std::printf("\"precision\": %s, \"quantisation\": ",
              json_quote(precision_name(c.precision)).c_str());
  if (c.is_int8()) {
    std::printf("{\"spectral\": %s, \"depth_head\": %s, \"activations\": %zu}, ",
                json_quote(precision_name(c.quantisation.spectral)).c_str(),
                json_quote(precision_name(c.quantisation.depth_head)).c_str(),
                c.quantisation.activations.size());
  } else {
    std::printf("null, ");
  }
  std::printf(
      "\"backbone\": \"%s\", \"stem_width\": %d, \"stage_planes\": [%s], "
      "\"feature_widths\": [%s], \"latent\": %d, \"decoder_tail\": [%s], \"head_width\": %d, ",
      backbone_name(c.backbone), c.stem_width, joined(c.stage_planes, ", ").c_str(),
      joined(feature_widths(c), ", ").c_str(), c.latent, joined(c.decoder_tail, ", ").c_str(),
      c.head_width);
  std::printf("\"input_h\": %d, \"input_w\": %d, \"num_classes\": %d, \"class_names\": [",
              c.input_h, c.input_w, c.num_classes);
  for (std::size_t i = 0; i < c.class_names.size(); ++i) {
    std::printf("%s%s", i == 0 ? "" : ", ", json_quote(c.class_names[i]).c_str());
  }
  std::printf(
      "], \"macs_per_frame\": %llu, \"arena_bytes\": %zu, \"arena_lower_bound_bytes\": %zu, "
      "\"weight_bytes\": %zu, \"threads\": %d, \"isa\": %s, \"provenance\": %s",
      static_cast<unsigned long long>(r.plan.macs_per_frame), r.plan.memory.arena_bytes,
      r.plan.memory.arena_lower_bound_bytes, r.plan.memory.weight_bytes, r.threads,
      json_quote(r.isa).c_str(), r.provenance ? json_one_line(*r.provenance).c_str() : "null");
  if (!r.provenance_warning.empty()) {
    std::printf(", \"provenance_warning\": %s", json_quote(r.provenance_warning).c_str());
  }
  std::printf("}\n");
}

}  // namespace

int cmd_inspect(const Args& args) {
  auto threads = args.get_int("threads");
  if (!threads) return fail(threads.status());
  auto model = Model::load(args.positional()[0]);
  if (!model) return fail(model.status());
  auto engine_opts = engine_options(args);
  if (!engine_opts) return fail(engine_opts.status());
  EngineOptions opts = *engine_opts;
  auto report = make_report(*model, opts);
  if (!report) return fail(report.status());
  if (!report->provenance_warning.empty()) {
    std::fprintf(stderr, "panonav: warning: %s: %s\n", report->path.c_str(),
                 report->provenance_warning.c_str());
  }
  if (args.flag("json")) {
    print_json(*report, model->config());
  } else {
    print_text(*report, model->config());
  }
  return 0;
}

}  // namespace panonav::app
