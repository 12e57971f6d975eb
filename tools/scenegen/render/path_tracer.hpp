// SPDX-License-Identifier: Apache-2.0
// Per pixel: the exact truth from the centre ray (depth and label of the first surface that is
// not glass, whether it is the robot's body) and the colour from jittered samples, each a path
// of the camera ray and `bounces` diffuse bounces with the direct light of the area lights
// sampled at every surface (next-event estimation with shadow rays).
//
// Light transport, in short (docs/RENDERING.md has the reasons):
//  - AreaLight rectangles are emitters outside the meshes: a camera ray that meets one before a
//    mesh sees its radiance; a bounce ray that meets one adds nothing, since the shadow rays
//    already counted it. Only their front side (cross(edge_a, edge_b)) emits.
//  - Emissive materials (lamp shades, sky quads) glow where the camera sees them; they light
//    other surfaces only with RenderOptions::emission_lights_scene.
//  - A ray that leaves the scene sees `sky`.
//  - Glass adds opacity times its own lit colour and passes the rest; shadow rays pass it.
//
// The colour comes out in parts so that the noisiest, the light of the bounces, can be filtered
// apart from the textures (indirect_filter.hpp): what the first surface's own light gives, the
// factor (albedo) by which that surface turns incoming bounce light into colour, and the
// incoming bounce light itself.
#pragma once

#include <cstdint>
#include <vector>

#include "render/embree_scene.hpp"
#include "render/equirect.hpp"
#include "render/material_lookup.hpp"
#include "render/pixel_samples.hpp"
#include "render/render_options.hpp"
#include "render/sampling.hpp"

namespace panonav::scenegen {

struct PreparedLight {
  Vec3f corner, edge_a, edge_b;
  Vec3f normal;      // unit, the emitting side
  Vec3f plane_dual;  // cross(edge_a, edge_b) / |.|^2: parallelogram coordinates of a point
  Vec3f centre;
  float area = 0.0f;
  Vec3f radiance;
  float power = 0.0f;  // luminance times area
};

// Where a row's outputs go: pointers to the row's first pixel in each plane (3 floats a pixel
// for the Vec3f planes).
struct RowOutput {
  float* depth;
  std::uint8_t* labels;
  std::uint8_t* robot_mask;
  float* direct;           // emission, lights and sky seen, direct light at the first surface
  float* modulation;       // the first surface's diffuse reflectance, glass in front included
  float* incoming;         // the light arriving there by bounces (over the reflectance), 0 if none
  float* incoming_weight;  // 1 a pixel: the share of the bounce samples that found a surface
  float* position;         // the truth ray's hit (+inf when it misses)
  float* normal;           // and its normal, facing the camera
};

class PathTracer {
 public:
  PathTracer(const TriangleScene& scene, const EmbreeScene& embree, const MaterialLookup& lookup,
             const RenderOptions& options);

  // Row v of every output. Safe to call from several threads for different rows.
  void render_row(int v, const RowOutput& out) const;

 private:
  struct Hit {
    bool found = false;
    float t = 0.0f;
    SurfacePoint point;
  };
  struct SampleColour {
    Vec3f direct;
    Vec3f modulation;
    Vec3f incoming;  // already times modulation
    bool bounced = false;
  };

  // The centre rays of row v: depth, label, robot mask, and the hit for the filter.
  void truth_row(int v, const RowOutput& out) const;
  // The colour of sample j, whose camera ray has been traced (`first`).
  SampleColour camera_sample(const RTCRayHit& first, const PixelSamples& s, int j,
                             PixelRng& rng) const;
  // The light arriving at `origin` from `dir` by a path of `depth` bounces so far.
  Vec3f bounce_radiance(Vec3f origin, Vec3f dir, int depth, const PixelSamples& s, int j,
                        PixelRng& rng) const;
  Hit intersect(Vec3f origin, Vec3f dir, float tnear) const;
  Hit hit_from(const RTCRayHit& ray) const;
  // The nearest front side of a light along the ray in (tnear, tmax), or -1.
  int light_on_ray(Vec3f origin, Vec3f dir, float tnear, float tmax) const;
  // Reflected direct light at p towards `wo`. At the first surface from light_samples lights
  // chosen with stratified choices (or every light, RenderOptions::sample_all_lights), at later
  // surfaces from one light chosen by `choice`.
  Vec3f direct_first(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo, Vec3f wo,
                     const PixelSamples& s, int j) const;
  Vec3f direct_one(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo, Vec3f wo,
                   Point2f point, float choice) const;
  // A light index with probability 1 / inverse_probability, or -1 when none can reach p.
  int choose_light(const SurfacePoint& p, float choice, float& inverse_probability) const;
  Vec3f light_sample(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo, Vec3f wo,
                     const PreparedLight& light, Point2f point) const;

  const TriangleScene& scene_;
  const EmbreeScene& embree_;
  const MaterialLookup& lookup_;
  const RenderOptions& options_;
  std::vector<PreparedLight> lights_;
  Rotation3 rotation_;
  Vec3f origin_;
  Vec3f sky_;
  float pixel_angle_;
  int bounce_samples_;
  std::vector<double> cos_azimuth_, sin_azimuth_;  // of each column's centre
};

// For the light-sampling half of the tracer (path_tracer_lights.cpp).
RTCRayHit make_embree_ray(Vec3f origin, Vec3f dir, float tnear, float tfar);
inline Vec3f to_v3(const std::array<float, 3>& a) {
  return {a[0], a[1], a[2]};
}

}  // namespace panonav::scenegen
