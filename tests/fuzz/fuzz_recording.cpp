// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as a raw recording (platform/replay/recording_format.hpp).
// Beyond "no crash, no sanitizer report" it checks the parser's promises: every error names the
// source; an accepted header re-encodes to exactly the bytes it came from (so no field is
// accepted loosely or ignored); the size check accepts exactly frame_count whole records; every
// accepted record's payload lies inside the input and re-encodes to its own bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>

#include "replay/recording_format.hpp"

namespace {

constexpr const char* kSource = "fuzz.pnrec";

void check(bool ok) {
  if (!ok) std::abort();
}

void check_error(const panonav::Status& s) {
  check(!s.is_ok());
  check(s.message().rfind(std::string(kSource) + ": ", 0) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace panonav::replay;
  const std::span<const std::uint8_t> input(data, size);
  auto h = parse_recording_header(input, kSource);
  if (!h.is_ok()) {
    check_error(h.status());
    return 0;
  }
  std::array<std::uint8_t, kRecordingHeaderBytes> again{};
  encode_recording_header(*h, again);
  check(std::memcmp(again.data(), data, again.size()) == 0);
  check(h->width >= 1 && h->height >= 1 && h->frame_bytes >= 1 &&
        h->frame_bytes <= kMaxRecordingFrameBytes);

  const panonav::Status sized = check_recording_size(*h, size, kSource);
  const std::uint64_t complete = (size - kRecordingHeaderBytes) / h->record_bytes();
  if (sized.is_ok()) {
    check(complete == h->frame_count && h->record_offset(complete) == size);
  } else {
    check_error(sized);
  }
  // Records are parsed whether or not the size check passed, as a damaged file is read.
  unsigned sum = 0;
  const std::uint64_t n = complete < 4096 ? complete : 4096;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t offset = h->record_offset(i);
    const auto rec = input.subspan(offset, kFrameRecordHeaderBytes);
    auto r = parse_frame_record(rec, *h, offset, kSource);
    if (!r.is_ok()) {
      check_error(r.status());
      continue;
    }
    check(r->bytes_used >= 1 && r->bytes_used <= h->frame_bytes && r->timestamp_ns >= 0);
    std::array<std::uint8_t, kFrameRecordHeaderBytes> rec_again{};
    encode_frame_record(*r, rec_again);
    check(std::memcmp(rec_again.data(), rec.data(), rec.size()) == 0);
    // Reads every payload byte so that AddressSanitizer sees a record that strays.
    const std::uint8_t* payload = data + offset + kFrameRecordHeaderBytes;
    for (std::uint32_t k = 0; k < r->bytes_used; ++k) sum += payload[k];
  }
  volatile unsigned sink = sum;
  (void)sink;
  return 0;
}
