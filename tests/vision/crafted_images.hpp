// SPDX-License-Identifier: Apache-2.0
// JPEG and PNG files built byte by byte, for the tests that need a header no encoder would write
// (a declared size far beyond the pixels, hundreds of scans) or damage in a known place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace panonav::testing {

using Bytes = std::vector<std::uint8_t>;

inline Bytes file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline void put_be16(Bytes* b, unsigned v) {
  b->push_back(static_cast<std::uint8_t>(v >> 8));
  b->push_back(static_cast<std::uint8_t>(v));
}

inline void put_be32(Bytes* b, std::uint32_t v) {
  put_be16(b, v >> 16);
  put_be16(b, v & 0xFFFF);
}

// Offset of the first entropy-coded byte: the marker segments are walked by their lengths up to
// the first SOS (FF DA), whose segment the data follows. 0 if there is none.
inline std::size_t jpeg_scan_data_start(const Bytes& jpg) {
  std::size_t at = 2;  // after SOI
  while (at + 4 <= jpg.size() && jpg[at] == 0xFF) {
    const std::size_t len = (static_cast<std::size_t>(jpg[at + 2]) << 8) | jpg[at + 3];
    if (jpg[at + 1] == 0xDA) return at + 2 + len;
    at += 2 + len;
  }
  return 0;
}

// Offset of the first marker segment FF `marker`, walking segments as above; 0 if none.
inline std::size_t jpeg_segment(const Bytes& jpg, std::uint8_t marker) {
  std::size_t at = 2;
  while (at + 4 <= jpg.size() && jpg[at] == 0xFF) {
    if (jpg[at + 1] == marker) return at;
    if (jpg[at + 1] == 0xDA) return 0;
    at += 2 + ((static_cast<std::size_t>(jpg[at + 2]) << 8) | jpg[at + 3]);
  }
  return 0;
}

// A greyscale progressive JPEG (SOF2) that declares `width` x `height` and holds `scans` DC
// scans of one block each: tiny whatever size it declares, and valid up to its entropy data,
// which covers only the first block (the rest of a large image is missing).
inline Bytes progressive_gray_jpeg(unsigned width, unsigned height, int scans = 1) {
  Bytes b = {0xFF, 0xD8};
  b.insert(b.end(), {0xFF, 0xDB, 0x00, 0x43, 0x00});  // DQT: table 0, all ones
  b.insert(b.end(), 64, 1);
  b.insert(b.end(), {0xFF, 0xC2, 0x00, 0x0B, 0x08});  // SOF2, 8-bit
  put_be16(&b, height);
  put_be16(&b, width);
  b.insert(b.end(), {0x01, 0x01, 0x11, 0x00});  // one component: id 1, 1x1, table 0
  // DHT: DC table 0 with one code of length 1 (bit 0) for category 0, "no change".
  b.insert(b.end(), {0xFF, 0xC4, 0x00, 0x14, 0x00, 0x01});
  b.insert(b.end(), 15, 0);
  b.push_back(0x00);
  for (int s = 0; s < scans; ++s) {
    // SOS: component 1, tables 0/0, Ss = 0, Se = 0, Ah = Al = 0 (a DC first scan), then one
    // block's code (0) padded with ones.
    b.insert(b.end(), {0xFF, 0xDA, 0x00, 0x08, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x7F});
  }
  b.insert(b.end(), {0xFF, 0xD9});
  return b;
}

// CRC-32 as PNG defines it (ISO 3309, polynomial 0xEDB88320, reflected), bit by bit.
inline std::uint32_t png_crc(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

inline void put_png_chunk(Bytes* b, const char type[4], const Bytes& data) {
  put_be32(b, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = b->size();
  b->insert(b->end(), type, type + 4);
  b->insert(b->end(), data.begin(), data.end());
  put_be32(b, png_crc(b->data() + start, b->size() - start));
}

// An 8-bit RGB PNG that declares `width` x `height` with valid CRCs, and whose IDAT holds only
// a few bytes (one stored deflate block of zeros): far too little for the declared rows.
inline Bytes rgb_png_declaring(std::uint32_t width, std::uint32_t height) {
  Bytes b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Bytes ihdr;
  put_be32(&ihdr, width);
  put_be32(&ihdr, height);
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  put_png_chunk(&b, "IHDR", ihdr);
  // zlib header 78 01, a final stored block of 4 zero bytes, no Adler-32 (never reached).
  put_png_chunk(&b, "IDAT", {0x78, 0x01, 0x01, 0x04, 0x00, 0xFB, 0xFF, 0, 0, 0, 0});
  put_png_chunk(&b, "IEND", {});
  return b;
}

}  // namespace panonav::testing
