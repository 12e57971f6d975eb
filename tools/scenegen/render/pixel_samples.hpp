// SPDX-License-Identifier: Apache-2.0
// The sample patterns of one pixel: each dimension of the path (where in the pixel, which
// light, where on it, which way the bounce goes) stratified over the pixel's samples.
#pragma once

#include <cstddef>
#include <vector>

#include "render/sampling.hpp"

namespace panonav::scenegen {

struct PixelSamples {
  int spp = 1;
  int light_samples = 1;
  int bounce_samples = 0;
  std::vector<Point2f> jitter;         // spp
  std::vector<Point2f> light_points;   // per light: spp * light_samples
  std::vector<Point2f> light_choice;   // spp * light_samples: x chooses the light
  std::vector<Point2f> bounce;         // bounce_samples: the first bounce's direction
  std::vector<Point2f> bounce_light;   // bounce_samples: the point on the light chosen there
  std::vector<Point2f> bounce_choice;  // bounce_samples: x chooses that light
  void resize(int lights) {
    const std::size_t n = static_cast<std::size_t>(spp) * light_samples;
    jitter.resize(spp);
    light_points.resize(lights * n);
    light_choice.resize(n);
    bounce.resize(bounce_samples);
    bounce_light.resize(bounce_samples);
    bounce_choice.resize(bounce_samples);
  }
  // The pixel's own dimensions first, so that adding a light leaves the jitter and the bounce
  // directions where they were.
  void fill(PixelRng& rng, int lights) {
    const int n = spp * light_samples;
    stratified_points(rng, spp, jitter.data());
    stratified_points(rng, bounce_samples, bounce.data());
    stratified_points(rng, bounce_samples, bounce_light.data());
    stratified_points(rng, bounce_samples, bounce_choice.data());
    stratified_points(rng, n, light_choice.data());
    for (int l = 0; l < lights; ++l) stratified_points(rng, n, &light_points[l * n]);
  }
};

}  // namespace panonav::scenegen
