// SPDX-License-Identifier: Apache-2.0
// A TriangleScene as an Embree scene: one triangle geometry per non-empty mesh, owned here and
// released with it. Embree reports errors through a callback, not return values; the device
// collects them so that every step here can turn them into a Status naming what failed.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "panonav/status.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

// Embree's messages since the last take(); shared with the error callback, which may run on any
// thread that calls into the device.
class EmbreeErrorLog;

class EmbreeDevice {
 public:
  // `config` is Embree's device configuration string. Two build threads by default, the
  // development machine's cores, fixed rather than taken from the render's thread count so
  // that the tree, which decides ties between equal hit distances, does not depend on it.
  static Result<EmbreeDevice> create(const std::string& config = "threads=2");

  EmbreeDevice(EmbreeDevice&& other) noexcept;
  EmbreeDevice& operator=(EmbreeDevice&& other) noexcept;
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  ~EmbreeDevice();

  RTCDevice handle() const { return device_; }
  // OK, or `what` with Embree's error code and messages since the last check.
  Status check(const std::string& what) const;

 private:
  EmbreeDevice(RTCDevice device, std::unique_ptr<EmbreeErrorLog> log);
  RTCDevice device_ = nullptr;
  std::unique_ptr<EmbreeErrorLog> log_;
};

enum class BvhQuality : std::uint8_t {
  kLow,     // Embree's fastest build (Morton codes): for scenes traced with few rays
  kMedium,  // binned SAH: slower to build, faster to trace; the default for one frame of a room
  kHigh,    // spatial splits: for scenes traced many times
};

// Per triangle: whether rays pass it for depth and labels (SurfaceMaterial::opacity < 1).
struct MeshSurfaceFlags {
  std::vector<std::uint8_t> glass;  // one per triangle
  bool any_glass = false;
};

class EmbreeScene {
 public:
  // InvalidArgument (naming the mesh) for malformed meshes: positions not in threes, uvs not
  // two per vertex, an index, material or texture out of range, a material count that is not
  // one per triangle, non-finite coordinates. Embree's own failures as Internal.
  static Result<EmbreeScene> build(const EmbreeDevice& device, const TriangleScene& scene,
                                   BvhQuality quality = BvhQuality::kMedium);

  EmbreeScene(EmbreeScene&& other) noexcept;
  EmbreeScene& operator=(EmbreeScene&& other) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  ~EmbreeScene();

  RTCScene handle() const { return scene_; }
  // The TriangleScene::meshes index of an Embree geometry id.
  int mesh_of_geometry(unsigned geometry) const { return mesh_of_geometry_[geometry]; }
  const MeshSurfaceFlags& flags_of_mesh(int mesh) const { return flags_[mesh]; }
  std::size_t triangle_count() const { return triangles_; }

 private:
  EmbreeScene() = default;
  RTCScene scene_ = nullptr;
  std::vector<int> mesh_of_geometry_;
  // Heap storage so that the addresses the filter callbacks hold survive a move of the scene.
  std::unique_ptr<std::vector<MeshSurfaceFlags>> flags_holder_;
  const MeshSurfaceFlags* flags_ = nullptr;
  std::size_t triangles_ = 0;
};

// A ray context that tells the glass filter whether to pass glass (the exact depth and label
// ray, shadow rays) or stop at it (colour rays, which shade the pane). Embree hands the context
// to the filter, which casts it back, so `base` must come first.
struct GlassAwareContext {
  RTCIntersectContext base;
  bool pass_glass = false;
};

inline void init_glass_context(GlassAwareContext& context, bool pass_glass) {
  rtcInitIntersectContext(&context.base);
  context.pass_glass = pass_glass;
}

}  // namespace panonav::scenegen
