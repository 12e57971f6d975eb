// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as a model file. Beyond "no crash, no sanitizer report",
// it checks the loader's promises: every error names the source, and an accepted model's
// tensors are exactly the expected ones, each span inside the input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "panonav/model.hpp"

namespace {

constexpr const char* kSource = "fuzz.safetensors";

void check(bool ok) {
  if (!ok) std::abort();
}

void check_model(const panonav::Model& m, std::span<const std::byte> input) {
  const std::vector<panonav::TensorSpec> specs = panonav::expected_tensors(m.config());
  check(m.tensors().size() == specs.size());
  unsigned sum = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const panonav::TensorInfo& t = m.tensors()[i];
    check(t.name == specs[i].name && t.shape == specs[i].shape);
    check(t.dtype == panonav::DType::kF32);
    check(t.data.size() == static_cast<std::size_t>(t.element_count()) * 4);
    check(t.data.empty() || (t.data.data() >= input.data() &&
                             t.data.data() + t.data.size() <= input.data() + input.size()));
    check(m.find(t.name) == &t);
    // Reads every byte so that AddressSanitizer sees any span that strays.
    for (std::byte b : t.data) sum += std::to_integer<unsigned>(b);
  }
  volatile unsigned sink = sum;
  (void)sink;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> input(reinterpret_cast<const std::byte*>(data), size);
  panonav::Result<panonav::Model> r = panonav::Model::from_bytes(input, kSource);
  if (r.is_ok()) {
    check_model(*r, input);
  } else {
    check(r.status().code() != panonav::StatusCode::kOk);
    check(r.status().message().rfind(std::string(kSource) + ": ", 0) == 0);
  }
  return 0;
}
