// SPDX-License-Identifier: Apache-2.0
#include "model/safetensors.hpp"

#include <algorithm>
#include <array>

#include "model/json.hpp"

namespace panonav {
namespace {

struct DTypeEntry {
  DType dtype;
  const char* name;
  std::size_t size;
};

constexpr std::array<DTypeEntry, 10> kDTypes = {{
    {DType::kF32, "F32", 4},
    {DType::kF16, "F16", 2},
    {DType::kBF16, "BF16", 2},
    {DType::kI8, "I8", 1},
    {DType::kU8, "U8", 1},
    {DType::kI16, "I16", 2},
    {DType::kI32, "I32", 4},
    {DType::kI64, "I64", 8},
    {DType::kF64, "F64", 8},
    {DType::kBool, "BOOL", 1},
}};

std::string known_dtype_list() {
  std::string out;
  for (const DTypeEntry& e : kDTypes) {
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

// Built by appending: `"'" + std::string(s)` trips GCC 12's false -Wrestrict positive.
std::string quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

// The parse of one tensor entry before its byte range is placed in the file.
struct Entry {
  std::string name;
  DType dtype = DType::kF32;
  std::vector<std::int64_t> shape;
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
};

class HeaderReader {
 public:
  explicit HeaderReader(std::string_view source) : source_(source) {}

  Status corrupt(const std::string& what) const {
    return data_loss(std::string(source_) + ": " + what);
  }

  Status read_metadata(const json::Value& v, SafetensorsFile& out) const {
    if (!v.is_object()) {
      return corrupt("'__metadata__' must be an object of strings, found " +
                     std::string(json::kind_name(v.kind())));
    }
    out.has_metadata = true;
    for (const json::Member& m : v.members()) {
      if (!m.value.is_string()) {
        return corrupt("'__metadata__' entry " + quoted(m.key) + " must be a string, found " +
                       json::kind_name(m.value.kind()));
      }
      out.metadata.emplace_back(m.key, m.value.text());
    }
    return Status::ok();
  }

  Result<Entry> read_entry(const std::string& name, const json::Value& v) const {
    const std::string where = "tensor " + quoted(name);
    if (!v.is_object()) {
      return corrupt(where + ": expected an object {dtype, shape, data_offsets}, found " +
                     json::kind_name(v.kind()));
    }
    for (const json::Member& m : v.members()) {
      if (m.key != "dtype" && m.key != "shape" && m.key != "data_offsets") {
        return corrupt(where + ": unexpected field " + quoted(m.key) +
                       " (expected only dtype, shape, data_offsets)");
      }
    }
    Entry e;
    e.name = name;
    PANONAV_ASSIGN_OR_RETURN(e.dtype, read_dtype(where, v.find("dtype")));
    PANONAV_ASSIGN_OR_RETURN(e.shape, read_shape(where, v.find("shape")));
    PANONAV_RETURN_IF_ERROR(read_offsets(where, v.find("data_offsets"), e));

    std::int64_t elements = 1;
    for (std::int64_t d : e.shape) {
      if (__builtin_mul_overflow(elements, d, &elements)) {
        return corrupt(where + ": shape " + shape_text(e.shape) + " has more elements than " +
                       "fit in 64 bits");
      }
    }
    std::uint64_t bytes = 0;
    if (__builtin_mul_overflow(static_cast<std::uint64_t>(elements), dtype_size(e.dtype), &bytes)) {
      return corrupt(where + ": shape " + shape_text(e.shape) + " of " + dtype_name(e.dtype) +
                     " needs more bytes than fit in 64 bits");
    }
    if (e.end - e.begin != bytes) {
      return corrupt(where + ": data_offsets [" + std::to_string(e.begin) + "," +
                     std::to_string(e.end) + "] span " + std::to_string(e.end - e.begin) +
                     " bytes, expected " + std::to_string(bytes) + " for " + dtype_name(e.dtype) +
                     " " + shape_text(e.shape));
    }
    return e;
  }

  static std::string shape_text(const std::vector<std::int64_t>& shape) {
    std::string s = "[";
    for (std::size_t i = 0; i < shape.size(); ++i) {
      if (i) s += ",";
      s += std::to_string(shape[i]);
    }
    return s + "]";
  }

 private:
  Status missing(const std::string& where, const char* field) const {
    return corrupt(where + ": missing field '" + field + "'");
  }

  Result<DType> read_dtype(const std::string& where, const json::Value* v) const {
    if (v == nullptr) return missing(where, "dtype");
    if (!v->is_string()) {
      return corrupt(where + ": field 'dtype' must be a string, found " +
                     json::kind_name(v->kind()));
    }
    const std::optional<DType> d = dtype_from_name(v->text());
    if (!d) {
      return unsupported(std::string(source_) + ": " + where + ": unknown dtype " +
                         quoted(v->text()) + ", expected one of " + known_dtype_list());
    }
    return *d;
  }

  Result<std::vector<std::int64_t>> read_shape(const std::string& where,
                                               const json::Value* v) const {
    if (v == nullptr) return missing(where, "shape");
    if (!v->is_array()) {
      return corrupt(where + ": field 'shape' must be an array of integers, found " +
                     json::kind_name(v->kind()));
    }
    std::vector<std::int64_t> shape;
    shape.reserve(v->items().size());
    for (std::size_t i = 0; i < v->items().size(); ++i) {
      const json::Value& d = v->items()[i];
      const std::optional<std::int64_t> n = d.as_int64();
      if (!n || *n < 0) {
        return corrupt(where + ": field 'shape' entry " + std::to_string(i) +
                       " must be a non-negative 64-bit integer, found " + describe(d));
      }
      shape.push_back(*n);
    }
    return shape;
  }

  Status read_offsets(const std::string& where, const json::Value* v, Entry& e) const {
    if (v == nullptr) return missing(where, "data_offsets");
    if (!v->is_array() || v->items().size() != 2) {
      return corrupt(where + ": field 'data_offsets' must be an array [begin, end], found " +
                     (v->is_array() ? std::to_string(v->items().size()) + " entries"
                                    : std::string(json::kind_name(v->kind()))));
    }
    std::array<std::uint64_t, 2> be{};
    for (std::size_t i = 0; i < 2; ++i) {
      const json::Value& d = v->items()[i];
      const std::optional<std::int64_t> n = d.as_int64();
      if (!n || *n < 0) {
        return corrupt(where + ": field 'data_offsets' entry " + std::to_string(i) +
                       " must be a non-negative 64-bit integer, found " + describe(d));
      }
      be[i] = static_cast<std::uint64_t>(*n);
    }
    if (be[0] > be[1]) {
      return corrupt(where + ": data_offsets [" + std::to_string(be[0]) + "," +
                     std::to_string(be[1]) + "] end before they begin");
    }
    e.begin = be[0];
    e.end = be[1];
    return Status::ok();
  }

  static std::string describe(const json::Value& v) {
    if (v.is_number()) return v.text();
    return json::kind_name(v.kind());
  }

  std::string_view source_;
};

}  // namespace

const char* dtype_name(DType d) {
  for (const DTypeEntry& e : kDTypes) {
    if (e.dtype == d) return e.name;
  }
  return "?";
}

std::size_t dtype_size(DType d) {
  for (const DTypeEntry& e : kDTypes) {
    if (e.dtype == d) return e.size;
  }
  return 0;
}

std::optional<DType> dtype_from_name(std::string_view name) {
  for (const DTypeEntry& e : kDTypes) {
    if (name == e.name) return e.dtype;
  }
  return std::nullopt;
}

std::int64_t TensorInfo::element_count() const {
  // Shapes from parse_safetensors are checked not to overflow; -1 flags one that would.
  std::int64_t n = 1;
  for (std::int64_t d : shape) {
    if (d < 0 || __builtin_mul_overflow(n, d, &n)) return -1;
  }
  return n;
}

const std::string* SafetensorsFile::find_metadata(std::string_view key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return &v;
  }
  return nullptr;
}

Result<SafetensorsFile> parse_safetensors(std::span<const std::byte> bytes,
                                          std::string_view source) {
  const HeaderReader reader(source);
  const std::string src(source);
  if (bytes.size() < 8) {
    return data_loss(src + ": truncated: file has " + std::to_string(bytes.size()) +
                     " bytes, expected at least 8 (the header length)");
  }
  std::uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) {
    header_len =
        (header_len << 8) | std::to_integer<std::uint64_t>(bytes[static_cast<std::size_t>(i)]);
  }
  if (header_len > kMaxSafetensorsHeaderBytes) {
    return data_loss(src + ": header length " + std::to_string(header_len) +
                     " bytes exceeds the limit of " + std::to_string(kMaxSafetensorsHeaderBytes));
  }
  const std::uint64_t after_len = bytes.size() - 8;
  if (header_len > after_len) {
    return data_loss(src + ": truncated: header length says " + std::to_string(header_len) +
                     " bytes of header, file has " + std::to_string(after_len) +
                     " after the length");
  }
  const std::string_view header_text(reinterpret_cast<const char*>(bytes.data()) + 8,
                                     static_cast<std::size_t>(header_len));
  Result<json::Value> parsed = json::parse(header_text);
  if (!parsed.is_ok()) {
    return data_loss(src + ": header is not valid JSON (byte offsets count from file byte 8): " +
                     parsed.status().message());
  }
  const json::Value& root = *parsed;
  if (!root.is_object()) {
    return data_loss(src + ": header must be a JSON object, found " + json::kind_name(root.kind()));
  }

  SafetensorsFile out;
  std::vector<Entry> entries;
  entries.reserve(root.members().size());
  for (const json::Member& m : root.members()) {
    if (m.key == "__metadata__") {
      PANONAV_RETURN_IF_ERROR(reader.read_metadata(m.value, out));
      continue;
    }
    PANONAV_ASSIGN_OR_RETURN(Entry e, reader.read_entry(m.key, m.value));
    entries.push_back(std::move(e));
  }

  const std::uint64_t data_size = after_len - header_len;
  const std::byte* data = bytes.data() + 8 + header_len;
  const Entry* furthest = nullptr;
  for (const Entry& e : entries) {
    if (furthest == nullptr || e.end > furthest->end) furthest = &e;
  }
  const std::uint64_t used = furthest ? furthest->end : 0;
  if (used > data_size) {
    return data_loss(src + ": truncated: header says " + std::to_string(used) +
                     " bytes of data, file has " + std::to_string(data_size) + " (tensor " +
                     quoted(furthest->name) + " ends at " + std::to_string(used) + ")");
  }

  // The official format forbids holes and overlaps so that no byte of the data block is
  // shared or hidden (a file cannot smuggle a second payload); zero-size tensors take none.
  std::vector<const Entry*> by_offset;
  by_offset.reserve(entries.size());
  for (const Entry& e : entries) by_offset.push_back(&e);
  std::sort(by_offset.begin(), by_offset.end(), [](const Entry* a, const Entry* b) {
    return a->begin != b->begin ? a->begin < b->begin : a->end < b->end;
  });
  std::uint64_t covered = 0;
  const Entry* last = nullptr;
  for (const Entry* e : by_offset) {
    if (e->begin == e->end) continue;
    if (e->begin < covered) {
      return data_loss(src + ": tensors " + quoted(last->name) + " [" +
                       std::to_string(last->begin) + "," + std::to_string(last->end) + "] and " +
                       quoted(e->name) + " [" + std::to_string(e->begin) + "," +
                       std::to_string(e->end) + "] overlap");
    }
    if (e->begin > covered) {
      return data_loss(src + ": data bytes [" + std::to_string(covered) + "," +
                       std::to_string(e->begin) + ") before tensor " + quoted(e->name) +
                       " belong to no tensor (was a tensor removed from the header?)");
    }
    covered = e->end;
    last = e;
  }
  if (covered != data_size) {
    return data_loss(src + ": data bytes [" + std::to_string(covered) + "," +
                     std::to_string(data_size) + ") after the last tensor" +
                     (last != nullptr ? " " + quoted(last->name) : std::string()) +
                     " belong to no tensor (was a tensor removed from the header, or bytes "
                     "appended to the file?)");
  }

  out.tensors.reserve(entries.size());
  for (Entry& e : entries) {
    TensorInfo t;
    t.name = std::move(e.name);
    t.dtype = e.dtype;
    t.shape = std::move(e.shape);
    t.data = std::span<const std::byte>(data + e.begin, static_cast<std::size_t>(e.end - e.begin));
    out.tensors.push_back(std::move(t));
  }
  return out;
}

}  // namespace panonav
