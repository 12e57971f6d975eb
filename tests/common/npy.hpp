// SPDX-License-Identifier: Apache-2.0
// NumPy .npy files for tests: golden data made by Python tools, read back by C++ tests, and
// arrays written by C++ for inspection in Python. Little-endian float32, uint8 and int32 in
// C order, format versions 1.0 and 2.0; anything else (big-endian, Fortran order, other
// dtypes, version 3.0, truncated or oversized data) is refused with a message naming the file
// and the problem. The writer lays the header out the way numpy.save does, byte for byte.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::testing {

static_assert(std::endian::native == std::endian::little,
              "npy.hpp copies little-endian file data straight into memory");

template <typename T>
struct NpyDtype;
template <>
struct NpyDtype<float> {
  static constexpr std::string_view kDescr = "<f4";
  static constexpr std::string_view kName = "little-endian float32";
};
template <>
struct NpyDtype<std::uint8_t> {
  // One byte has no byte order; numpy writes '|u1', older writers '<u1'.
  static constexpr std::string_view kDescr = "|u1";
  static constexpr std::string_view kName = "uint8";
};
template <>
struct NpyDtype<std::int32_t> {
  static constexpr std::string_view kDescr = "<i4";
  static constexpr std::string_view kName = "little-endian int32";
};

template <typename T>
struct NpyArray {
  std::vector<std::size_t> shape;  // empty for a 0-d array (one element)
  std::vector<T> data;             // C order

  std::size_t size() const { return data.size(); }
  std::size_t dim(std::size_t i) const { return shape.at(i); }
};

namespace npy_detail {

inline constexpr char kMagic[] = "\x93NUMPY";
inline constexpr std::size_t kMagicLen = 6;
inline constexpr std::size_t kAlign = 64;
// numpy leaves room for the first axis to grow to this many digits without rewriting.
inline constexpr std::size_t kGrowthDigits = 21;

inline Status fail(const std::string& name, const std::string& what) {
  return data_loss(name + ": " + what);
}

inline std::size_t skip_spaces(std::string_view s, std::size_t i) {
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return i;
}

// Position just after "'key':" (either quote style), or npos.
inline std::size_t find_value(std::string_view header, std::string_view key) {
  for (char q : {'\'', '"'}) {
    const std::string needle = std::string(1, q) + std::string(key) + std::string(1, q);
    std::size_t at = header.find(needle);
    if (at == std::string_view::npos) continue;
    at = skip_spaces(header, at + needle.size());
    if (at < header.size() && header[at] == ':') return skip_spaces(header, at + 1);
  }
  return std::string_view::npos;
}

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

inline Status parse_header(const std::string& name, std::string_view h, Header& out) {
  std::size_t at = find_value(h, "descr");
  if (at == std::string_view::npos || at >= h.size() || (h[at] != '\'' && h[at] != '"')) {
    return fail(name, "header has no 'descr' string");
  }
  const std::size_t end = h.find(h[at], at + 1);
  if (end == std::string_view::npos) return fail(name, "unterminated 'descr' in header");
  out.descr = std::string(h.substr(at + 1, end - at - 1));

  at = find_value(h, "fortran_order");
  if (at == std::string_view::npos) return fail(name, "header has no 'fortran_order'");
  if (h.substr(at, 4) == "True") {
    out.fortran_order = true;
  } else if (h.substr(at, 5) == "False") {
    out.fortran_order = false;
  } else {
    return fail(name, "'fortran_order' is neither True nor False");
  }

  at = find_value(h, "shape");
  if (at == std::string_view::npos || at >= h.size() || h[at] != '(') {
    return fail(name, "header has no 'shape' tuple");
  }
  ++at;
  out.shape.clear();
  while (true) {
    at = skip_spaces(h, at);
    if (at >= h.size()) return fail(name, "unterminated 'shape' tuple");
    if (h[at] == ')') break;
    if (h[at] < '0' || h[at] > '9') return fail(name, "'shape' holds a non-integer");
    std::size_t v = 0;
    while (at < h.size() && h[at] >= '0' && h[at] <= '9') {
      const std::size_t digit = static_cast<std::size_t>(h[at] - '0');
      if (v > (SIZE_MAX - digit) / 10) return fail(name, "'shape' entry overflows");
      v = v * 10 + digit;
      ++at;
    }
    out.shape.push_back(v);
    at = skip_spaces(h, at);
    if (at < h.size() && h[at] == ',') ++at;
  }
  return Status::ok();
}

template <typename T>
bool descr_matches(std::string_view descr) {
  if constexpr (sizeof(T) == 1) {
    return descr == "|u1" || descr == "<u1" || descr == ">u1";
  } else {
    return descr == NpyDtype<T>::kDescr;
  }
}

inline std::uint32_t read_le(const std::byte* p, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

inline std::string shape_repr(std::span<const std::size_t> shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

}  // namespace npy_detail

// Parses the bytes of a whole .npy file; `name` only labels error messages.
template <typename T>
Result<NpyArray<T>> parse_npy(std::span<const std::byte> bytes, const std::string& name) {
  using npy_detail::fail;
  if (bytes.size() < npy_detail::kMagicLen + 2 ||
      std::memcmp(bytes.data(), npy_detail::kMagic, npy_detail::kMagicLen) != 0) {
    return fail(name, "not a .npy file (bad magic)");
  }
  const int major = static_cast<int>(bytes[6]);
  const int minor = static_cast<int>(bytes[7]);
  std::size_t len_bytes = 0;
  if (major == 1 && minor == 0) {
    len_bytes = 2;
  } else if (major == 2 && minor == 0) {
    len_bytes = 4;
  } else {
    return Status(StatusCode::kUnsupported,
                  name + ": .npy format version " + std::to_string(major) + "." +
                      std::to_string(minor) + " is not supported (only 1.0 and 2.0)");
  }
  const std::size_t prefix = npy_detail::kMagicLen + 2 + len_bytes;
  if (bytes.size() < prefix) return fail(name, "truncated header length");
  const std::size_t header_len = npy_detail::read_le(bytes.data() + 8, len_bytes);
  if (bytes.size() < prefix + header_len) return fail(name, "truncated header");
  const std::string_view header(reinterpret_cast<const char*>(bytes.data() + prefix), header_len);
  npy_detail::Header h;
  PANONAV_RETURN_IF_ERROR(npy_detail::parse_header(name, header, h));
  if (!npy_detail::descr_matches<T>(h.descr)) {
    return Status(StatusCode::kUnsupported, name + ": dtype '" + h.descr + "', expected '" +
                                                std::string(NpyDtype<T>::kDescr) + "' (" +
                                                std::string(NpyDtype<T>::kName) + ")");
  }
  if (h.fortran_order) {
    return Status(StatusCode::kUnsupported,
                  name + ": Fortran-order arrays are not supported (save a C-order copy)");
  }
  std::size_t count = 1;
  for (std::size_t d : h.shape) {
    if (d != 0 && count > SIZE_MAX / sizeof(T) / d) return fail(name, "shape too large");
    count *= d;
  }
  const std::size_t data_bytes = count * sizeof(T);
  const std::size_t have = bytes.size() - prefix - header_len;
  if (have != data_bytes) {
    return fail(name, "shape " + npy_detail::shape_repr(h.shape) + " needs " +
                          std::to_string(data_bytes) + " data bytes, file has " +
                          std::to_string(have));
  }
  NpyArray<T> out;
  out.shape = std::move(h.shape);
  out.data.resize(count);
  if (data_bytes > 0) std::memcpy(out.data.data(), bytes.data() + prefix + header_len, data_bytes);
  return out;
}

inline Result<std::vector<std::byte>> read_file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return not_found(path + ": cannot open");
  std::vector<char> chars((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return io_error(path + ": read failed");
  std::vector<std::byte> bytes(chars.size());
  if (!chars.empty()) std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

template <typename T>
Result<NpyArray<T>> read_npy(const std::string& path) {
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::byte> bytes, read_file_bytes(path));
  return parse_npy<T>(bytes, path);
}

// The bytes numpy.save would write for this array (version 1.0 unless the header needs 2.0).
template <typename T>
Result<std::vector<std::byte>> encode_npy(std::span<const std::size_t> shape,
                                          std::span<const T> data) {
  std::size_t count = 1;
  for (std::size_t d : shape) count *= d;
  if (count != data.size()) {
    return invalid_argument("encode_npy: shape " + npy_detail::shape_repr(shape) + " holds " +
                            std::to_string(count) + " elements, data has " +
                            std::to_string(data.size()));
  }
  std::string header = "{'descr': '" + std::string(NpyDtype<T>::kDescr) +
                       "', 'fortran_order': False, 'shape': " + npy_detail::shape_repr(shape) +
                       ", }";
  if (!shape.empty()) {
    const std::size_t digits = std::to_string(shape[0]).size();
    if (digits < npy_detail::kGrowthDigits) header.append(npy_detail::kGrowthDigits - digits, ' ');
  }
  std::size_t len_bytes = 2;
  const auto padding = [&](std::size_t lb) {
    const std::size_t used = npy_detail::kMagicLen + 2 + lb + header.size() + 1;
    return npy_detail::kAlign - used % npy_detail::kAlign;  // numpy pads a full 64 when aligned
  };
  std::size_t pad = padding(len_bytes);
  if (header.size() + 1 + pad > 0xFFFF) {
    len_bytes = 4;
    pad = padding(len_bytes);
  }
  header.append(pad, ' ');
  header.push_back('\n');
  std::vector<std::byte> out;
  out.reserve(npy_detail::kMagicLen + 2 + len_bytes + header.size() + data.size_bytes());
  for (std::size_t i = 0; i < npy_detail::kMagicLen; ++i) {
    out.push_back(static_cast<std::byte>(npy_detail::kMagic[i]));
  }
  out.push_back(static_cast<std::byte>(len_bytes == 2 ? 1 : 2));
  out.push_back(std::byte{0});
  const std::size_t hl = header.size();
  for (std::size_t i = 0; i < len_bytes; ++i)
    out.push_back(static_cast<std::byte>((hl >> (8 * i)) & 0xFF));
  for (char c : header) out.push_back(static_cast<std::byte>(c));
  const auto* raw = reinterpret_cast<const std::byte*>(data.data());
  out.insert(out.end(), raw, raw + data.size_bytes());
  return out;
}

template <typename T>
Status write_npy(const std::string& path, std::span<const std::size_t> shape,
                 std::span<const T> data) {
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::byte> bytes, encode_npy<T>(shape, data));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return io_error(path + ": cannot open for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) return io_error(path + ": write failed");
  return Status::ok();
}

}  // namespace panonav::testing
