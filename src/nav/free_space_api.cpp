// SPDX-License-Identifier: Apache-2.0
// The public FreeSpace and its option functions (panonav/free_space.hpp): the nav code behind a
// pointer, so that its tables and helpers stay out of the installed headers.
#include <memory>
#include <utility>

#include "nav/free_space.hpp"
#include "nav/free_space_config.hpp"
#include "panonav/free_space.hpp"

namespace panonav {

Status validate_free_space_options(const FreeSpaceOptions& options) {
  return nav::validate(options);
}

Result<FreeSpaceOptions> parse_free_space_config(std::string_view text, const std::string& name) {
  return nav::parse_free_space_config(text, name);
}

Result<FreeSpaceOptions> read_free_space_config(const std::string& path) {
  return nav::read_free_space_config(path);
}

struct FreeSpace::State {
  nav::FreeSpace impl;
};

Result<FreeSpace> FreeSpace::create(const FreeSpaceOptions& options, int width, int height) {
  PANONAV_ASSIGN_OR_RETURN(nav::FreeSpace impl, nav::FreeSpace::create(options, width, height));
  return FreeSpace(std::make_unique<State>(State{std::move(impl)}));
}

FreeSpace::FreeSpace(std::unique_ptr<State> state) : state_(std::move(state)) {}
FreeSpace::FreeSpace(FreeSpace&&) noexcept = default;
FreeSpace& FreeSpace::operator=(FreeSpace&&) noexcept = default;
FreeSpace::~FreeSpace() = default;

Status FreeSpace::compute(DepthView depth, LabelView labels, SectorScan& out) {
  return state_->impl.compute(depth, labels, out);
}
const FreeSpaceDiagnostics& FreeSpace::diagnostics() const {
  return state_->impl.diagnostics();
}
void FreeSpace::reset_history() {
  state_->impl.reset_history();
}
const FreeSpaceOptions& FreeSpace::options() const {
  return state_->impl.options();
}

}  // namespace panonav
