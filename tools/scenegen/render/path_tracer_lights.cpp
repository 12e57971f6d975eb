// SPDX-License-Identifier: Apache-2.0
// The light-sampling half of the path tracer: which light a ray meets, which light a surface
// asks, and the shadow ray that decides whether it gets the light.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "render/path_tracer.hpp"

namespace panonav::scenegen {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;
// Shadow rays start this far off the surface (metres), as the bounce rays do.
constexpr float kOffset = 2e-4f;
// A shadow ray's sample carries at most this much of cos cos A / d^2: the projected solid angle
// of a whole light never exceeds pi, so only a sample very near the light is cut (which would
// otherwise be a bright speck at a few samples per pixel).
constexpr float kMaxGeometry = std::numbers::pi_v<float>;

float max_abs(Vec3f p) {
  return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

}  // namespace

int PathTracer::light_on_ray(Vec3f o, Vec3f d, float tnear, float tmax) const {
  int best = -1;
  // A light flush with a mesh (a panel on the ceiling) must win the tie against it.
  float nearest = tmax * (1.0f + 1e-4f) + 1e-4f;
  for (std::size_t i = 0; i < lights_.size(); ++i) {
    const PreparedLight& l = lights_[i];
    const float denom = dot(d, l.normal);
    if (denom >= 0.0f) continue;  // parallel or the back side
    const float t = dot(l.corner - o, l.normal) / denom;
    if (!(t > tnear) || t >= nearest) continue;
    const Vec3f q = o + d * t - l.corner;
    const float a = dot(cross(q, l.edge_b), l.plane_dual);
    const float b = dot(cross(l.edge_a, q), l.plane_dual);
    if (a < 0.0f || a > 1.0f || b < 0.0f || b > 1.0f) continue;
    nearest = t;
    best = static_cast<int>(i);
  }
  return best;
}

Vec3f PathTracer::light_sample(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo,
                               Vec3f wo, const PreparedLight& light, Point2f point) const {
  const Vec3f target = light.corner + light.edge_a * point.x + light.edge_b * point.y;
  const Vec3f to = target - p.position;
  const float d2 = dot(to, to);
  if (!(d2 > 0.0f)) return {};
  const float dist = std::sqrt(d2);
  const Vec3f wi = to * (1.0f / dist);
  const float cos_s = dot(p.normal, wi);
  const float cos_l = -dot(light.normal, wi);
  if (cos_s <= 0.0f || cos_l <= 0.0f) return {};
  const float offset = kOffset * (1.0f + max_abs(p.position));
  const Vec3f o = p.position + p.normal * offset;
  GlassAwareContext context;
  init_glass_context(context, /*pass_glass=*/true);
  RTCRay ray = make_embree_ray(o, wi, 0.0f, dist * (1.0f - 1e-4f) - offset).ray;
  rtcOccluded1(embree_.handle(), &context.base, &ray);
  if (ray.tfar < 0.0f) return {};  // Embree marks an occluded ray with tfar = -inf
  const float geometry = std::min(kMaxGeometry, cos_s * cos_l * light.area / d2);
  // Lambert plus a normalised Phong lobe around the mirror direction.
  Vec3f f = albedo * ((1.0f - m.specular) * kInvPi);
  if (m.specular > 0.0f) {
    const Vec3f r = p.normal * (2.0f * dot(p.normal, wo)) - wo;
    const float c = std::max(0.0f, dot(r, wi));
    const float lobe = m.specular * (m.shininess + 2.0f) * 0.5f * kInvPi *
                       std::pow(c, std::max(1.0f, m.shininess));
    f += Vec3f{lobe, lobe, lobe};
  }
  return f * light.radiance * geometry;
}

Vec3f PathTracer::direct_first(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo,
                               Vec3f wo, const PixelSamples& s, int j) const {
  Vec3f sum;
  const int n = s.spp * s.light_samples;
  const std::size_t first = static_cast<std::size_t>(j) * s.light_samples;
  if (!options_.sample_all_lights) {
    for (int k = 0; k < s.light_samples; ++k) {
      float weight = 0.0f;
      const int l = choose_light(p, s.light_choice[first + k].x, weight);
      if (l < 0) continue;
      sum += light_sample(p, m, albedo, wo, lights_[l], s.light_points[l * n + first + k]) * weight;
    }
    return sum * (1.0f / static_cast<float>(s.light_samples));
  }
  for (std::size_t l = 0; l < lights_.size(); ++l) {
    const PreparedLight& light = lights_[l];
    // A point behind the light's plane cannot see its front.
    if (dot(p.position - light.corner, light.normal) <= 0.0f) continue;
    Vec3f light_sum;
    for (int k = 0; k < s.light_samples; ++k) {
      light_sum += light_sample(p, m, albedo, wo, light, s.light_points[l * n + first + k]);
    }
    sum += light_sum * (1.0f / static_cast<float>(s.light_samples));
  }
  return sum;
}

int PathTracer::choose_light(const SurfacePoint& p, float choice,
                             float& inverse_probability) const {
  // In proportion to what the light's centre would give here, with floors on the cosines so
  // that a light whose centre is hidden from a corner of it is still tried sometimes.
  constexpr int kMaxLights = 64;
  const int count = static_cast<int>(lights_.size());
  if (count > kMaxLights) {
    // More lights than a room has: all equally likely, which needs no table.
    const int l = std::min(count - 1, static_cast<int>(choice * static_cast<float>(count)));
    if (dot(p.position - lights_[l].corner, lights_[l].normal) <= 0.0f) return -1;
    inverse_probability = static_cast<float>(count);
    return l;
  }
  float weight[kMaxLights];
  float total = 0.0f;
  for (int l = 0; l < count; ++l) {
    const PreparedLight& light = lights_[l];
    weight[l] = 0.0f;
    if (dot(p.position - light.corner, light.normal) <= 0.0f) continue;
    const Vec3f to = light.centre - p.position;
    const float d2 = dot(to, to);
    const float inv_d = 1.0f / std::sqrt(d2);
    const float cosines = std::max(0.05f, dot(p.normal, to) * inv_d) *
                          std::max(0.05f, -dot(light.normal, to) * inv_d);
    weight[l] = light.power * cosines / std::max(d2, light.area);
    total += weight[l];
  }
  if (!(total > 0.0f)) return -1;
  float pick = choice * total;
  int l = 0;
  while (l + 1 < count && (pick >= weight[l] || weight[l] == 0.0f)) {
    pick -= weight[l];
    ++l;
  }
  if (weight[l] == 0.0f) return -1;
  inverse_probability = total / weight[l];
  return l;
}

Vec3f PathTracer::direct_one(const SurfacePoint& p, const SurfaceMaterial& m, Vec3f albedo,
                             Vec3f wo, Point2f point, float choice) const {
  float weight = 0.0f;
  const int l = choose_light(p, choice, weight);
  if (l < 0) return {};
  return light_sample(p, m, albedo, wo, lights_[l], point) * weight;
}

}  // namespace panonav::scenegen
