// SPDX-License-Identifier: Apache-2.0
// Model: a checked safetensors file. Everything is validated here, once, so that the engine
// can index tensors by name without re-checking shapes.
#include "panonav/model.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "model/file_mapping.hpp"
#include "model/safetensors.hpp"

namespace panonav {

struct Model::Impl {
  FileMapping mapping;  // empty for from_bytes
  std::string source;
  FredsnetConfig config;
  std::vector<TensorInfo> tensors;   // in the order of expected_tensors(config)
  std::vector<std::size_t> by_name;  // indices into tensors, sorted by name
  std::vector<std::pair<std::string, std::string>> metadata;  // the header's, in its order
};

namespace {

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

std::string and_more(std::size_t total) {
  if (total <= 1) return "";
  return " (and " + std::to_string(total - 1) + " more)";
}

// Indices of `tensors` sorted by name, for binary search.
std::vector<std::size_t> name_index(const std::vector<TensorInfo>& tensors) {
  std::vector<std::size_t> idx(tensors.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return tensors[a].name < tensors[b].name; });
  return idx;
}

const TensorInfo* lookup(const std::vector<TensorInfo>& tensors,
                         const std::vector<std::size_t>& by_name, std::string_view name) {
  auto it =
      std::lower_bound(by_name.begin(), by_name.end(), name,
                       [&](std::size_t i, std::string_view n) { return tensors[i].name < n; });
  if (it == by_name.end() || tensors[*it].name != name) return nullptr;
  return &tensors[*it];
}

Result<FredsnetConfig> read_config(const SafetensorsFile& file, const std::string& src) {
  if (!file.has_metadata) {
    return not_found(src +
                     ": header has no '__metadata__'; expected key 'panonav' with the "
                     "architecture configuration");
  }
  const std::string* text = file.find_metadata("panonav");
  if (text == nullptr) {
    return not_found(src +
                     ": '__metadata__' has no key 'panonav' (the architecture "
                     "configuration)");
  }
  Result<FredsnetConfig> config = parse_fredsnet_config(*text);
  if (!config.is_ok()) {
    return Status(config.status().code(),
                  src + ": metadata 'panonav': " + config.status().message());
  }
  return config;
}

// Orders the file's tensors like `specs`, or says which tensor does not match.
Result<std::vector<TensorInfo>> match_tensors(std::vector<TensorInfo> found,
                                              const std::vector<TensorSpec>& specs,
                                              const std::string& src) {
  const std::vector<std::size_t> by_name = name_index(found);
  std::vector<bool> used(found.size(), false);
  std::vector<std::size_t> order;  // index into found for each spec
  order.reserve(specs.size());
  std::vector<const TensorSpec*> missing;
  for (const TensorSpec& spec : specs) {
    const TensorInfo* t = lookup(found, by_name, spec.name);
    if (t == nullptr) {
      missing.push_back(&spec);
      continue;
    }
    const auto i = static_cast<std::size_t>(t - found.data());
    used[i] = true;
    order.push_back(i);
  }
  if (!missing.empty()) {
    return not_found(src + ": missing tensor '" + missing.front()->name + "'" +
                     and_more(missing.size()));
  }
  std::size_t extra = 0;
  const TensorInfo* first_extra = nullptr;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (used[i]) continue;
    if (first_extra == nullptr) first_extra = &found[i];
    ++extra;
  }
  if (first_extra != nullptr) {
    return invalid_argument(src + ": unexpected tensor '" + first_extra->name + "'" +
                            and_more(extra));
  }

  std::vector<TensorInfo> out;
  out.reserve(specs.size());
  for (std::size_t k = 0; k < specs.size(); ++k) {
    TensorInfo& t = found[order[k]];
    if (t.dtype != specs[k].dtype) {
      return unsupported(src + ": tensor '" + t.name + "' has dtype " + dtype_name(t.dtype) +
                         ", expected " + dtype_name(specs[k].dtype));
    }
    if (t.shape != specs[k].shape) {
      return invalid_argument(src + ": tensor '" + t.name + "' has shape " + shape_text(t.shape) +
                              ", expected " + shape_text(specs[k].shape));
    }
    out.push_back(std::move(t));
  }
  return out;
}

// Values the engine cannot run: a NaN or infinite fp32 value turns every output it reaches into
// garbage (depth 0, labels all one class) without any error, and -128 breaks the symmetric
// int8 weight scheme of docs/MODEL_FORMAT.md. One pass over the data at load time.
Status check_values(const TensorInfo& t, const std::string& src) {
  const std::byte* p = t.data.data();
  const std::size_t n = static_cast<std::size_t>(t.element_count());
  if (t.dtype == DType::kF32) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, p + 4 * i, 4);  // the mapping may be unaligned
      if ((bits & 0x7F800000u) == 0x7F800000u) {
        return invalid_argument(src + ": tensor '" + t.name + "' holds " +
                                ((bits & 0x007FFFFFu) != 0 ? "NaN" : "an infinity") +
                                " at element " + std::to_string(i) + "; weights must be finite");
      }
    }
  } else if (t.dtype == DType::kI8) {
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<std::int8_t>(p[i]) == -128) {
        return invalid_argument(src + ": tensor '" + t.name + "' holds -128 at element " +
                                std::to_string(i) +
                                "; int8 weights are symmetric, in [-127, 127] "
                                "(docs/MODEL_FORMAT.md)");
      }
    }
  }
  return Status::ok();
}

}  // namespace

Result<std::unique_ptr<Model::Impl>> Model::validate(std::span<const std::byte> bytes,
                                                     std::string source) {
  PANONAV_ASSIGN_OR_RETURN(SafetensorsFile file, parse_safetensors(bytes, source));
  PANONAV_ASSIGN_OR_RETURN(FredsnetConfig config, read_config(file, source));
  const std::vector<TensorSpec> specs = expected_tensors(config);
  PANONAV_ASSIGN_OR_RETURN(std::vector<TensorInfo> tensors,
                           match_tensors(std::move(file.tensors), specs, source));
  for (const TensorInfo& t : tensors) PANONAV_RETURN_IF_ERROR(check_values(t, source));
  auto impl = std::make_unique<Model::Impl>();
  impl->source = std::move(source);
  impl->config = std::move(config);
  impl->tensors = std::move(tensors);
  impl->by_name = name_index(impl->tensors);
  impl->metadata = std::move(file.metadata);
  return impl;
}

Result<Model> Model::load(const std::string& path) {
  PANONAV_ASSIGN_OR_RETURN(FileMapping mapping, FileMapping::open(path));
  // The mapping's address does not change when it moves into Impl, so the spans stay valid.
  PANONAV_ASSIGN_OR_RETURN(std::unique_ptr<Impl> impl, validate(mapping.bytes(), path));
  impl->mapping = std::move(mapping);
  return Model(std::move(impl));
}

Result<Model> Model::from_bytes(std::span<const std::byte> bytes, std::string source_name) {
  PANONAV_ASSIGN_OR_RETURN(std::unique_ptr<Impl> impl, validate(bytes, std::move(source_name)));
  return Model(std::move(impl));
}

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

const FredsnetConfig& Model::config() const {
  return impl_->config;
}

const TensorInfo* Model::find(std::string_view name) const {
  return lookup(impl_->tensors, impl_->by_name, name);
}

std::span<const TensorInfo> Model::tensors() const {
  return impl_->tensors;
}

const std::string& Model::source_name() const {
  return impl_->source;
}

const std::string* Model::metadata(std::string_view key) const {
  for (const auto& [k, v] : impl_->metadata) {
    if (k == key) return &v;
  }
  return nullptr;
}

}  // namespace panonav
