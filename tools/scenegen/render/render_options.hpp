// SPDX-License-Identifier: Apache-2.0
// How a photoreal panorama is rendered, and what comes out.
#pragma once

#include <cstdint>
#include <vector>

#include "ray_caster.hpp"
#include "render/camera_effects.hpp"
#include "render/embree_scene.hpp"
#include "render/film.hpp"

namespace panonav::scenegen {

struct RenderOptions {
  int width = 256;
  int height = 128;
  // Colour samples per pixel (jittered over the pixel, stratified) and, at the first surface,
  // shadow rays per colour sample, each to a light chosen in proportion to its expected
  // contribution (stratified over the pixel's samples). The defaults hold 10 panoramas/s at
  // 256 x 128 on the 2-core development machine (docs/RENDERING.md).
  int samples_per_pixel = 8;
  int light_samples = 1;
  // light_samples shadow rays to every light instead: less noise, a ray per light per sample.
  bool sample_all_lights = false;
  // Whether emissive materials light other surfaces (found by bounce rays alone, so a small
  // bright one is specks at few samples); off, they glow in view only, and a lamp that should
  // light the room needs an AreaLight.
  bool emission_lights_scene = false;
  // Diffuse bounces after the first surface, each with a shadow ray to one light chosen by its
  // expected contribution, for bounce_samples of the pixel's samples (at most all). 0 bounces
  // gives direct light only.
  int bounces = 1;
  int bounce_samples = 4;
  // The bounce light is filtered along surfaces over this many pixels each way
  // (indirect_filter.hpp); 0 leaves its grain.
  int indirect_filter_radius = 6;
  int threads = 2;
  BvhQuality bvh_quality = BvhQuality::kMedium;
  // Box projection scale for meshes without texture coordinates.
  float box_repeats_per_metre = 1.0f;
  FilmOptions film;
  CameraEffects effects;  // neutral by default
};

// Seconds spent in each stage, for the benchmark.
struct RenderTimings {
  double bvh_s = 0.0;       // scene checks and Embree's BVH build
  double textures_s = 0.0;  // linear-light mip chains of the textures in use
  double render_s = 0.0;    // the rays: truth and colour
  double effects_s = 0.0;   // exposure, camera effects, tone curve, sRGB, JPEG
};

// The Panorama fields (rgb after the camera effects, depth, labels) plus the robot's own pixels
// and the linear image before exposure.
struct PhotorealPanorama : Panorama {
  std::vector<std::uint8_t> robot_mask;  // 1 where the first non-glass hit is the robot's body
  std::vector<float> hdr;                // H x W x 3 linear radiance, before exposure
  RenderTimings timings;
};

}  // namespace panonav::scenegen
