// SPDX-License-Identifier: Apache-2.0
// The photoreal panorama of a TriangleScene (docs/RENDERING.md): Embree's BVH of the meshes,
// exact depth and labels from each pixel's centre ray, colour from a path tracer with soft
// shadows and a diffuse bounce, then exposure, the camera effects, the tone curve and sRGB.
// The result depends on the scene (its seed included) and the options, never on the thread
// count.
#pragma once

#include "panonav/status.hpp"
#include "render/embree_scene.hpp"
#include "render/render_options.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// InvalidArgument for sizes or sample counts that are not positive, a thread count outside
// 1-256, or a malformed scene (EmbreeScene::build); Internal for Embree's and libjpeg's
// failures.
Result<PhotorealPanorama> render_photoreal(const TriangleScene& scene,
                                           const RenderOptions& options);

// The same on a device made once: creating one costs more than a small panorama's BVH.
Result<PhotorealPanorama> render_photoreal(const EmbreeDevice& device, const TriangleScene& scene,
                                           const RenderOptions& options);

}  // namespace panonav::scenegen
