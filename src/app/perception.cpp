// SPDX-License-Identifier: Apache-2.0
#include "app/perception.hpp"

#include <cstddef>
#include <vector>

#include "app/self_mask_file.hpp"

namespace panonav::app {

Result<Perception> Perception::create(Engine& engine, const nav::FreeSpaceOptions& options) {
  const FredsnetConfig& c = engine.config();
  if (options.floor_label >= c.num_classes || options.ceiling_label >= c.num_classes) {
    return invalid_argument("sectors: floor_label " + std::to_string(options.floor_label) +
                            " / ceiling_label " + std::to_string(options.ceiling_label) +
                            " outside the model's " + std::to_string(c.num_classes) + " classes");
  }
  // The mask image is copied into FreeSpace's tables; its bytes are needed only until then.
  nav::FreeSpaceOptions o = options;
  std::vector<std::uint8_t> mask;
  PANONAV_RETURN_IF_ERROR(attach_self_mask(o, c.input_w, c.input_h, &mask));
  PANONAV_ASSIGN_OR_RETURN(nav::FreeSpace fs, nav::FreeSpace::create(o, c.input_w, c.input_h));
  return Perception(engine, std::move(fs));
}

Status Perception::run(const float* input, SectorScan& out) {
  PANONAV_RETURN_IF_ERROR(engine_->run(input, 0, &outputs_));
  const auto w = static_cast<std::size_t>(outputs_.width);
  return free_space_.compute({outputs_.depth, outputs_.width, outputs_.height, w},
                             {outputs_.labels, outputs_.width, outputs_.height, w}, out);
}

PerceptionReport Perception::report() const {
  const nav::FreeSpaceDiagnostics& d = free_space_.diagnostics();
  PerceptionReport r;
  r.depth_scale = d.depth_scale;
  r.mount_suspect = d.mount.mount_suspect;
  r.mount_roll_rad = d.mount.roll_rad;
  r.mount_pitch_rad = d.mount.pitch_rad;
  r.configured_roll_rad = free_space_.options().roll_rad;
  r.configured_pitch_rad = free_space_.options().pitch_rad;
  return r;
}

}  // namespace panonav::app
