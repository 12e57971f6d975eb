// SPDX-License-Identifier: Apache-2.0
// Built without PANONAV_WITH_IMAGE_IO: there is no PNG decoder.
#include "eval/scene_images.hpp"

namespace panonav::eval {

Status read_scene_images(const SceneFiles& files, SceneImages&) {
  return unsupported(files.rgb + ": this build has no PNG support (PANONAV_WITH_IMAGE_IO=OFF)");
}

}  // namespace panonav::eval
