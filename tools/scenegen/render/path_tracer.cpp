// SPDX-License-Identifier: Apache-2.0
#include "render/path_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace panonav::scenegen {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Secondary rays start this far off the surface (metres): well above float rounding at room
// scale, well below anything a camera could resolve.
constexpr float kOffset = 2e-4f;
// A pane in front of a pane in front of ...: enough for double glazing seen at an angle.
constexpr int kMaxGlassLayers = 6;

float max_abs(Vec3f p) {
  return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

Vec3f offset_point(const SurfacePoint& p) {
  return p.position + p.normal * (kOffset * (1.0f + max_abs(p.position)));
}

}  // namespace

RTCRayHit make_embree_ray(Vec3f o, Vec3f d, float tnear, float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x;
  rh.ray.dir_y = d.y;
  rh.ray.dir_z = d.z;
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

PathTracer::PathTracer(const TriangleScene& scene, const EmbreeScene& embree,
                       const MaterialLookup& lookup, const RenderOptions& options)
    : scene_(scene),
      embree_(embree),
      lookup_(lookup),
      options_(options),
      rotation_(camera_to_world(scene.camera)),
      origin_{static_cast<float>(scene.camera.position[0]),
              static_cast<float>(scene.camera.position[1]),
              static_cast<float>(scene.camera.position[2])},
      sky_(to_v3(scene.sky)),
      pixel_angle_(std::numbers::pi_v<float> / static_cast<float>(options.height)),
      bounce_samples_(options.bounces == 0 ? 0
                                           : std::clamp(options.bounce_samples, 1,
                                                        std::max(1, options.samples_per_pixel))) {
  for (const AreaLight& a : scene.lights) {
    PreparedLight l;
    l.corner = to_v3(a.corner);
    l.edge_a = to_v3(a.edge_a);
    l.edge_b = to_v3(a.edge_b);
    const Vec3f n = cross(l.edge_a, l.edge_b);
    const float n2 = dot(n, n);
    l.area = std::sqrt(n2);
    if (!(l.area > 0.0f)) continue;  // a degenerate rectangle emits nothing
    l.normal = n * (1.0f / l.area);
    l.plane_dual = n * (1.0f / n2);
    l.radiance = to_v3(a.radiance);
    l.power = luminance(l.radiance) * l.area;
    l.centre = l.corner + (l.edge_a + l.edge_b) * 0.5f;
    lights_.push_back(l);
  }
  cos_azimuth_.resize(options.width);
  sin_azimuth_.resize(options.width);
  for (int u = 0; u < options.width; ++u) {
    const double az = std::numbers::pi * (1.0 - 2.0 * (u + 0.5) / options.width);
    cos_azimuth_[u] = std::cos(az);
    sin_azimuth_[u] = std::sin(az);
  }
}

void PathTracer::render_row(int v, const RowOutput& out) const {
  const int width = options_.width, height = options_.height;
  PixelSamples s;
  s.spp = std::max(1, options_.samples_per_pixel);
  s.light_samples = std::max(1, options_.light_samples);
  s.bounce_samples = bounce_samples_;
  s.resize(static_cast<int>(lights_.size()));
  truth_row(v, out);
  std::vector<RTCRayHit> primary(s.spp);
  const double el = std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / height;
  const double ce = std::cos(el), se = std::sin(el);
  for (int u = 0; u < width; ++u) {
    const std::uint64_t pixel = static_cast<std::uint64_t>(v) * width + u;
    const double ca = cos_azimuth_[u], sa = sin_azimuth_[u];
    const Vec3d c = rotation_.apply({ce * ca, ce * sa, se});

    // Jittered directions to first order about the centre: a pixel spans ~1 degree, where the
    // second-order term is far below anything the colour could show, and this saves the
    // trigonometry of every sample.
    const double dx = -2.0 * std::numbers::pi / width, dy = -std::numbers::pi / height;
    const Vec3d along_x = rotation_.apply({-ce * sa * dx, ce * ca * dx, 0.0});
    const Vec3d along_y = rotation_.apply({-se * ca * dy, -se * sa * dy, ce * dy});

    PixelRng rng(hash_key(scene_.seed, pixel, 1));
    s.fill(rng, static_cast<int>(lights_.size()));
    Vec3f direct, modulation, bounced_light, bounced_modulation;
    int bounced = 0;
    for (int j = 0; j < s.spp; ++j) {
      const double ox = s.jitter[j].x - 0.5, oy = s.jitter[j].y - 0.5;
      const Vec3f dir = normalized({static_cast<float>(c[0] + ox * along_x[0] + oy * along_y[0]),
                                    static_cast<float>(c[1] + ox * along_x[1] + oy * along_y[1]),
                                    static_cast<float>(c[2] + ox * along_x[2] + oy * along_y[2])});
      primary[j] = make_embree_ray(origin_, dir, 0.0f, kInf);
    }
    // The pixel's camera rays together: they are nearly parallel, which Embree traces as
    // packets faster than one by one.
    GlassAwareContext context;
    init_glass_context(context, /*pass_glass=*/false);
    context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(embree_.handle(), &context.base, primary.data(), static_cast<unsigned>(s.spp),
                   sizeof(RTCRayHit));
    for (int j = 0; j < s.spp; ++j) {
      const SampleColour sample = camera_sample(primary[j], s, j, rng);
      direct += sample.direct;
      modulation += sample.modulation;
      if (sample.bounced && luminance(sample.modulation) > 0.0f) {
        bounced_light += sample.incoming;
        bounced_modulation += sample.modulation;
        ++bounced;
      }
    }
    const float inv = 1.0f / static_cast<float>(s.spp);
    direct = direct * inv;
    modulation = modulation * inv;
    // The light that arrived, as the ratio of what the bounces gave to the reflectance they
    // went through: free of the texture, which the filter must not smear.
    const auto ratio = [](float a, float b) { return b > 0.0f ? a / b : 0.0f; };
    const Vec3f incoming{ratio(bounced_light.x, bounced_modulation.x),
                         ratio(bounced_light.y, bounced_modulation.y),
                         ratio(bounced_light.z, bounced_modulation.z)};
    out.incoming_weight[u] =
        s.bounce_samples > 0 ? static_cast<float>(bounced) / static_cast<float>(s.bounce_samples)
                             : 0.0f;
    for (int k = 0; k < 3; ++k) {
      out.direct[3 * u + k] = (&direct.x)[k];
      out.modulation[3 * u + k] = (&modulation.x)[k];
      out.incoming[3 * u + k] = (&incoming.x)[k];
    }
  }
}

void PathTracer::truth_row(int v, const RowOutput& out) const {
  const int width = options_.width;
  std::vector<RTCRayHit> rays(width);
  const double el = std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / options_.height;
  const double ce = std::cos(el), se = std::sin(el);
  for (int u = 0; u < width; ++u) {
    const Vec3d d = rotation_.apply({ce * cos_azimuth_[u], ce * sin_azimuth_[u], se});
    rays[u] = make_embree_ray(
        origin_, {static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2])},
        0.0f, kInf);
  }
  GlassAwareContext context;
  init_glass_context(context, /*pass_glass=*/true);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(embree_.handle(), &context.base, rays.data(), static_cast<unsigned>(width),
                 sizeof(RTCRayHit));
  for (int u = 0; u < width; ++u) {
    const RTCRayHit& rh = rays[u];
    float* position = &out.position[3 * u];
    float* normal = &out.normal[3 * u];
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      out.depth[u] = kInf;
      out.labels[u] = kUnknown;
      out.robot_mask[u] = 0;
      position[0] = position[1] = position[2] = kInf;
      normal[0] = normal[1] = normal[2] = 0.0f;
      continue;
    }
    const TriangleMesh& mesh = scene_.meshes[embree_.mesh_of_geometry(rh.hit.geomID)];
    out.depth[u] = rh.ray.tfar;
    out.robot_mask[u] = mesh.robot_body ? 1 : 0;
    out.labels[u] = mesh.robot_body ? kUnknown : mesh.label;
    const Vec3f d{rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    const Vec3f p = origin_ + d * rh.ray.tfar;
    Vec3f n = normalized({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
    if (dot(n, d) > 0.0f) n = n * -1.0f;
    position[0] = p.x, position[1] = p.y, position[2] = p.z;
    normal[0] = n.x, normal[1] = n.y, normal[2] = n.z;
  }
}

PathTracer::Hit PathTracer::intersect(Vec3f origin, Vec3f dir, float tnear) const {
  GlassAwareContext context;
  init_glass_context(context, /*pass_glass=*/false);
  RTCRayHit rh = make_embree_ray(origin, dir, tnear, kInf);
  rtcIntersect1(embree_.handle(), &context.base, &rh);
  return hit_from(rh);
}

PathTracer::Hit PathTracer::hit_from(const RTCRayHit& rh) const {
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  const Vec3f origin{rh.ray.org_x, rh.ray.org_y, rh.ray.org_z};
  const Vec3f dir{rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
  h.found = true;
  h.t = rh.ray.tfar;
  h.point.mesh = embree_.mesh_of_geometry(rh.hit.geomID);
  h.point.triangle = rh.hit.primID;
  h.point.u = rh.hit.u;
  h.point.v = rh.hit.v;
  h.point.position = origin + dir * h.t;
  Vec3f n = normalized({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
  if (dot(n, dir) > 0.0f) n = n * -1.0f;  // surfaces are two-sided
  h.point.normal = n;
  return h;
}

PathTracer::SampleColour PathTracer::camera_sample(const RTCRayHit& first, const PixelSamples& s,
                                                   int j, PixelRng& rng) const {
  SampleColour c;
  Vec3f throughput{1.0f, 1.0f, 1.0f};
  const Vec3f dir{first.ray.dir_x, first.ray.dir_y, first.ray.dir_z};
  float tnear = 0.0f;
  for (int glass_layers = 0;;) {
    const Hit h = glass_layers == 0 ? hit_from(first) : intersect(origin_, dir, tnear);
    const int light = light_on_ray(origin_, dir, tnear, h.found ? h.t : kInf);
    if (light >= 0) {
      c.direct += throughput * lights_[light].radiance;
      return c;
    }
    if (!h.found) {
      c.direct += throughput * sky_;
      return c;
    }
    const SurfaceMaterial& m = lookup_.material(h.point);
    c.direct += throughput * to_v3(m.emission);
    const Vec3f wo = dir * -1.0f;
    const float cos_in = std::max(0.05f, dot(h.point.normal, wo));
    const Vec3f albedo = lookup_.albedo(h.point, h.t * pixel_angle_ / std::sqrt(cos_in));
    if (m.opacity < 1.0f) {
      if (m.opacity > 0.0f) {
        c.direct += throughput * direct_first(h.point, m, albedo, wo, s, j) * m.opacity;
      }
      throughput = throughput * (1.0f - m.opacity);
      if (++glass_layers > kMaxGlassLayers) return c;
      // On along the same ray: the origin stays, so t keeps measuring from it.
      tnear = h.t + kOffset * (1.0f + h.t);
      continue;
    }
    c.direct += throughput * direct_first(h.point, m, albedo, wo, s, j);
    c.modulation = throughput * albedo * (1.0f - m.specular);
    if (j < s.bounce_samples) {
      // A cosine-distributed bounce: the Lambertian weight cos / pi over the density cos / pi
      // leaves the diffuse reflectance (modulation) as the path's factor.
      const Vec3f next = cosine_direction(h.point.normal, s.bounce[j]);
      c.incoming = c.modulation * bounce_radiance(offset_point(h.point), next, 1, s, j, rng);
      c.bounced = true;
    }
    return c;
  }
}

Vec3f PathTracer::bounce_radiance(Vec3f origin, Vec3f dir, int depth, const PixelSamples& s, int j,
                                  PixelRng& rng) const {
  Vec3f radiance, throughput{1.0f, 1.0f, 1.0f};
  float tnear = 0.0f;
  for (int glass_layers = 0;;) {
    const Hit h = intersect(origin, dir, tnear);
    // A light met here was counted by the previous surface's shadow ray.
    if (light_on_ray(origin, dir, tnear, h.found ? h.t : kInf) >= 0) break;
    if (!h.found) {
      radiance += throughput * sky_;
      break;
    }
    const SurfaceMaterial& m = lookup_.material(h.point);
    // Emission lights the room only where asked: a bounce ray is the only way to find an
    // emissive mesh, and small bright ones (lamp shades) would be specks at a few samples.
    if (options_.emission_lights_scene) radiance += throughput * to_v3(m.emission);
    const Vec3f wo = dir * -1.0f;
    // The texture's mean: a bounce averages over a large area anyway.
    const Vec3f albedo = lookup_.albedo(h.point, 0.0f);
    if (m.opacity < 1.0f) {
      if (m.opacity > 0.0f) {
        radiance += throughput * m.opacity *
                    direct_one(h.point, m, albedo, wo, {rng.unit(), rng.unit()}, rng.unit());
      }
      throughput = throughput * (1.0f - m.opacity);
      if (++glass_layers > kMaxGlassLayers) break;
      tnear = h.t + kOffset * (1.0f + h.t);
      continue;
    }
    const bool first_bounce = depth == 1;
    const Point2f point = first_bounce ? s.bounce_light[j] : Point2f{rng.unit(), rng.unit()};
    const float choice = first_bounce ? s.bounce_choice[j].x : rng.unit();
    radiance += throughput * direct_one(h.point, m, albedo, wo, point, choice);
    if (depth >= options_.bounces) break;
    throughput = throughput * albedo * (1.0f - m.specular);
    if (std::max({throughput.x, throughput.y, throughput.z}) <= 0.0f) break;
    origin = offset_point(h.point);
    dir = cosine_direction(h.point.normal, {rng.unit(), rng.unit()});
    tnear = 0.0f;
    ++depth;
  }
  return radiance;
}

}  // namespace panonav::scenegen
