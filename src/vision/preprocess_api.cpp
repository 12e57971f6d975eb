// SPDX-License-Identifier: Apache-2.0
// The public Preprocessor (panonav/preprocess.hpp): the vision code's Preprocessor behind a
// pointer, so that its tables, decoder and ISA-specific loops stay out of the installed headers.
#include <memory>
#include <utility>

#include "panonav/preprocess.hpp"
#include "vision/preprocessor.hpp"

namespace panonav {

const char* preprocess_filter_name(PreprocessFilter filter) {
  switch (filter) {
    case PreprocessFilter::kAuto:
      return "auto";
    case PreprocessFilter::kArea:
      return "area";
    case PreprocessFilter::kBilinear:
      return "bilinear";
    case PreprocessFilter::kBicubic:
      return "bicubic";
  }
  return "unknown";
}

struct Preprocessor::State {
  vision::Preprocessor impl;
};

Result<Preprocessor> Preprocessor::create(const PreprocessOptions& options) {
  PANONAV_ASSIGN_OR_RETURN(vision::Preprocessor impl, vision::Preprocessor::create(options));
  return Preprocessor(std::make_unique<State>(State{std::move(impl)}));
}

Preprocessor::Preprocessor(std::unique_ptr<State> state) : state_(std::move(state)) {}
Preprocessor::Preprocessor(Preprocessor&&) noexcept = default;
Preprocessor& Preprocessor::operator=(Preprocessor&&) noexcept = default;
Preprocessor::~Preprocessor() = default;

const PreprocessOptions& Preprocessor::options() const {
  return state_->impl.options();
}
Status Preprocessor::process(const std::uint8_t* data, std::size_t bytes,
                             MutableFloatImageView out) {
  return state_->impl.process(data, bytes, out);
}
std::size_t Preprocessor::min_frame_bytes() const {
  return state_->impl.min_frame_bytes();
}
std::size_t Preprocessor::allocated_bytes() const {
  return state_->impl.allocated_bytes();
}

}  // namespace panonav
