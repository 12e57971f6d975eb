// SPDX-License-Identifier: Apache-2.0
#include "codecs/npy_file.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <string_view>

#include "base/file_io.hpp"

namespace panonav::codecs {
namespace {

// Element bytes are copied as they are, which is right only on a little-endian host; every
// target panonav supports (x86-64, aarch64, armhf) is one.
static_assert(std::endian::native == std::endian::little, "npy_file assumes a little-endian host");

constexpr std::string_view kMagic = "\x93NUMPY";
// numpy aligns the start of the data to 64 bytes so that it can be memory-mapped.
constexpr std::size_t kDataAlign = 64;

std::size_t item_size(NpyDtype dtype) {
  return dtype == NpyDtype::kFloat32 ? 4 : 1;
}

const char* descr_of(NpyDtype dtype) {
  return dtype == NpyDtype::kFloat32 ? "<f4" : "|u1";
}

std::string shape_text(std::span<const std::size_t> shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";  // Python's one-element tuple
  return s + ")";
}

// Product of the dimensions, or false on overflow.
bool element_count_of(std::span<const std::size_t> shape, std::size_t item, std::size_t* count) {
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) return false;
    n *= d;
  }
  if (n != 0 && item > std::numeric_limits<std::size_t>::max() / n) return false;
  *count = n;
  return true;
}

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
  bool has_descr = false, has_order = false, has_shape = false;
};

// The header is a Python dict literal; this accepts the subset numpy writes (string keys, a
// string, a bool and a tuple of integers as values) in any key order and spacing.
class HeaderParser {
 public:
  explicit HeaderParser(std::string_view text) : s_(text) {}

  // Empty on success, else what was wrong.
  std::string parse(Header* h) {
    skip_space();
    if (!consume('{')) return "header does not start with '{'";
    for (;;) {
      skip_space();
      if (consume('}')) break;
      std::string key;
      if (!read_string(&key)) return "expected a quoted key";
      skip_space();
      if (!consume(':')) return "expected ':' after '" + key + "'";
      skip_space();
      if (key == "descr") {
        if (!read_string(&h->descr)) return "'descr' is not a string";
        h->has_descr = true;
      } else if (key == "fortran_order") {
        if (!read_bool(&h->fortran_order)) return "'fortran_order' is not True or False";
        h->has_order = true;
      } else if (key == "shape") {
        std::string why = read_shape(&h->shape);
        if (!why.empty()) return why;
        h->has_shape = true;
      } else {
        return "unknown key '" + key + "'";
      }
      skip_space();
      if (consume(',')) continue;
      skip_space();
      if (consume('}')) break;
      return "expected ',' or '}'";
    }
    skip_space();
    if (pos_ != s_.size()) return "unexpected text after the dict";
    if (!h->has_descr || !h->has_order || !h->has_shape) {
      return "header lacks one of 'descr', 'fortran_order', 'shape'";
    }
    return {};
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t')) ++pos_;
  }
  bool consume(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool consume_word(std::string_view w) {
    if (s_.substr(pos_, w.size()) != w) return false;
    pos_ += w.size();
    return true;
  }
  bool read_string(std::string* out) {
    if (pos_ >= s_.size() || (s_[pos_] != '\'' && s_[pos_] != '"')) return false;
    const char quote = s_[pos_++];
    const std::size_t end = s_.find(quote, pos_);
    if (end == std::string_view::npos) return false;
    *out = std::string(s_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return true;
  }
  bool read_bool(bool* out) {
    if (consume_word("True")) {
      *out = true;
      return true;
    }
    if (consume_word("False")) {
      *out = false;
      return true;
    }
    return false;
  }
  std::string read_shape(std::vector<std::size_t>* shape) {
    if (!consume('(')) return "'shape' is not a tuple";
    for (;;) {
      skip_space();
      if (consume(')')) return {};
      if (pos_ >= s_.size() || s_[pos_] < '0' || s_[pos_] > '9') {
        return "'shape' holds something other than non-negative integers";
      }
      std::size_t d = 0;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') {
        const auto digit = static_cast<std::size_t>(s_[pos_++] - '0');
        if (d > (std::numeric_limits<std::size_t>::max() - digit) / 10) {
          return "a 'shape' dimension overflows";
        }
        d = d * 10 + digit;
      }
      shape->push_back(d);
      skip_space();
      if (consume(',')) continue;
      skip_space();
      if (consume(')')) return {};
      return "malformed 'shape' tuple";
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

Status check_dtype(const std::string& descr, const std::string& name, NpyDtype* dtype) {
  if (descr == "<f4") {
    *dtype = NpyDtype::kFloat32;
    return Status::ok();
  }
  // Byte order means nothing for one-byte elements, so numpy may write any of these.
  if (descr == "|u1" || descr == "<u1" || descr == ">u1" || descr == "=u1") {
    *dtype = NpyDtype::kUint8;
    return Status::ok();
  }
  if (descr == ">f4") return unsupported(name + ": big-endian float32 ('>f4') is not supported");
  return unsupported(name + ": dtype '" + descr +
                     "' is not supported (only float32 '<f4' and uint8 '|u1')");
}

std::uint32_t read_le(const std::uint8_t* p, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

const char* npy_dtype_name(NpyDtype dtype) {
  return dtype == NpyDtype::kFloat32 ? "float32" : "uint8";
}

std::size_t NpyArray::element_count() const {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

Result<NpyArray> parse_npy(std::span<const std::uint8_t> bytes, const std::string& name) {
  constexpr std::size_t kPreamble = 8;  // magic + major + minor
  if (bytes.size() < kPreamble + 2) {
    return data_loss(name + ": too short for a .npy file (" + std::to_string(bytes.size()) +
                     " bytes)");
  }
  if (std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    return data_loss(name + ": not a .npy file (bad magic)");
  }
  const unsigned major = bytes[6];
  const unsigned minor = bytes[7];
  // Version 1 stores the header length in 2 bytes; 2 and 3 in 4 bytes (3 only allows UTF-8 in
  // the header, which an ASCII parser reads the same).
  if (major < 1 || major > 3) {
    return unsupported(name + ": .npy version " + std::to_string(major) + "." +
                       std::to_string(minor) + " is not supported");
  }
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < kPreamble + len_bytes) return data_loss(name + ": truncated .npy header");
  const std::size_t header_len = read_le(bytes.data() + kPreamble, len_bytes);
  const std::size_t data_start = kPreamble + len_bytes + header_len;
  if (header_len > bytes.size() || data_start > bytes.size()) {
    return data_loss(name + ": truncated .npy header (" + std::to_string(header_len) +
                     " bytes declared, file has " + std::to_string(bytes.size()) + ")");
  }
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()) + kPreamble + len_bytes,
                              header_len);
  Header h;
  const std::string why = HeaderParser(text).parse(&h);
  if (!why.empty()) return data_loss(name + ": malformed .npy header: " + why);

  NpyArray a;
  PANONAV_RETURN_IF_ERROR(check_dtype(h.descr, name, &a.dtype));
  if (h.fortran_order && h.shape.size() > 1) {
    return unsupported(name + ": Fortran-order arrays are not supported (save with C order)");
  }
  std::size_t count = 0;
  if (!element_count_of(h.shape, item_size(a.dtype), &count)) {
    return data_loss(name + ": shape " + shape_text(h.shape) + " overflows");
  }
  const std::size_t need = count * item_size(a.dtype);
  const std::size_t have = bytes.size() - data_start;
  if (have < need) {
    return data_loss(name + ": truncated: shape " + shape_text(h.shape) + " of " +
                     npy_dtype_name(a.dtype) + " needs " + std::to_string(need) +
                     " data bytes, file has " + std::to_string(have));
  }
  if (have > need) {
    return data_loss(name + ": " + std::to_string(have - need) +
                     " unexpected bytes after the array data");
  }
  a.shape = std::move(h.shape);
  const std::uint8_t* data = bytes.data() + data_start;
  if (a.dtype == NpyDtype::kFloat32) {
    a.f32.resize(count);
    if (need > 0) std::memcpy(a.f32.data(), data, need);
  } else {
    a.u8.assign(data, data + need);
  }
  return a;
}

Result<NpyArray> read_npy(const std::string& path, std::uint64_t max_bytes) {
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes, read_input_file(path, max_bytes));
  return parse_npy(bytes, path);
}

Result<std::vector<std::uint8_t>> encode_npy(NpyDtype dtype, std::span<const std::size_t> shape,
                                             std::span<const std::uint8_t> data) {
  std::size_t count = 0;
  if (!element_count_of(shape, item_size(dtype), &count) ||
      count * item_size(dtype) != data.size()) {
    return invalid_argument("npy: shape " + shape_text(shape) + " of " + npy_dtype_name(dtype) +
                            " does not match " + std::to_string(data.size()) + " data bytes");
  }
  // Key order and spacing follow numpy's own writer, so the files differ from numpy's only in
  // the amount of space padding.
  std::string header = std::string("{'descr': '") + descr_of(dtype) +
                       "', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }";
  constexpr std::size_t kFixed = 10;                        // magic, version, 2-byte header length
  const std::size_t unpadded = kFixed + header.size() + 1;  // + the closing newline
  header.append((kDataAlign - unpadded % kDataAlign) % kDataAlign, ' ');
  header += '\n';
  if (header.size() > 0xFFFF) {
    return invalid_argument("npy: a rank-" + std::to_string(shape.size()) +
                            " header does not fit version 1.0");
  }
  std::vector<std::uint8_t> out;
  out.reserve(kFixed + header.size() + data.size());
  out.insert(out.end(), kMagic.begin(), kMagic.end());
  out.push_back(1);
  out.push_back(0);
  out.push_back(static_cast<std::uint8_t>(header.size() & 0xFF));
  out.push_back(static_cast<std::uint8_t>(header.size() >> 8));
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

Status write_npy_f32(const std::string& path, std::span<const std::size_t> shape,
                     std::span<const float> data, std::span<const std::string> inputs) {
  const auto bytes = std::as_bytes(data);
  Result<std::vector<std::uint8_t>> file =
      encode_npy(NpyDtype::kFloat32, shape,
                 {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  if (!file) return Status(file.status().code(), path + ": " + file.status().message());
  return write_output_file(path, *file, inputs);
}

Status write_npy_u8(const std::string& path, std::span<const std::size_t> shape,
                    std::span<const std::uint8_t> data, std::span<const std::string> inputs) {
  Result<std::vector<std::uint8_t>> file = encode_npy(NpyDtype::kUint8, shape, data);
  if (!file) return Status(file.status().code(), path + ": " + file.status().message());
  return write_output_file(path, *file, inputs);
}

}  // namespace panonav::codecs
