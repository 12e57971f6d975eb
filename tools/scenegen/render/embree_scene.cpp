// SPDX-License-Identifier: Apache-2.0
#include "render/embree_scene.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <mutex>
#include <utility>

namespace panonav::scenegen {

class EmbreeErrorLog {
 public:
  void add(RTCError code, const char* message) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!text_.empty()) text_ += "; ";
    text_ += error_name(code);
    if (message != nullptr && message[0] != '\0') {
      text_ += ": ";
      text_ += message;
    }
  }
  std::string take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(text_, std::string());
  }
  static const char* error_name(RTCError code) {
    switch (code) {
      case RTC_ERROR_NONE:
        return "no error";
      case RTC_ERROR_UNKNOWN:
        return "unknown error";
      case RTC_ERROR_INVALID_ARGUMENT:
        return "invalid argument";
      case RTC_ERROR_INVALID_OPERATION:
        return "invalid operation";
      case RTC_ERROR_OUT_OF_MEMORY:
        return "out of memory";
      case RTC_ERROR_UNSUPPORTED_CPU:
        return "unsupported CPU";
      case RTC_ERROR_CANCELLED:
        return "cancelled";
    }
    return "unrecognised error";
  }

 private:
  std::mutex mutex_;
  std::string text_;
};

namespace {

void on_embree_error(void* user, RTCError code, const char* message) {
  static_cast<EmbreeErrorLog*>(user)->add(code, message);
}

// Glass is invisible to the depth and label ray and to shadow rays (docs/RENDERING.md: panes
// are thin and nearly clear, so their shadow is left out), and a surface for colour rays.
void glass_filter(const RTCFilterFunctionNArguments* args) {
  const auto* flags = static_cast<const MeshSurfaceFlags*>(args->geometryUserPtr);
  const auto* context = reinterpret_cast<const GlassAwareContext*>(args->context);
  if (!context->pass_glass) return;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (flags->glass[prim] != 0) args->valid[i] = 0;
  }
}

bool all_finite(const std::vector<float>& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

Status check_mesh(const TriangleScene& scene, const TriangleMesh& mesh, std::size_t index) {
  const std::string what = "mesh " + std::to_string(index) + " (" + mesh.name + ")";
  if (mesh.positions.size() % 3 != 0) {
    return invalid_argument(what + ": positions are not in threes");
  }
  const std::size_t vertices = mesh.positions.size() / 3;
  if (!mesh.uvs.empty() && mesh.uvs.size() != 2 * vertices) {
    return invalid_argument(what + ": " + std::to_string(mesh.uvs.size()) + " uv values for " +
                            std::to_string(vertices) + " vertices");
  }
  if (mesh.indices.size() % 3 != 0) return invalid_argument(what + ": indices not in threes");
  const std::size_t triangles = mesh.indices.size() / 3;
  if (mesh.materials.size() != triangles) {
    return invalid_argument(what + ": " + std::to_string(mesh.materials.size()) +
                            " materials for " + std::to_string(triangles) + " triangles");
  }
  for (std::uint32_t i : mesh.indices) {
    if (i >= vertices) {
      return invalid_argument(what + ": vertex index " + std::to_string(i) + " of " +
                              std::to_string(vertices));
    }
  }
  for (std::uint16_t m : mesh.materials) {
    if (m >= scene.materials.size()) {
      return invalid_argument(what + ": material " + std::to_string(m) + " of " +
                              std::to_string(scene.materials.size()));
    }
  }
  if (!all_finite(mesh.positions) || !all_finite(mesh.uvs)) {
    return invalid_argument(what + ": a coordinate is not finite");
  }
  return Status::ok();
}

Status check_materials(const TriangleScene& scene) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const int t = scene.materials[i].texture;
    if (t < -1 || t >= static_cast<int>(scene.textures.size())) {
      return invalid_argument("material " + std::to_string(i) + ": texture " + std::to_string(t) +
                              " of " + std::to_string(scene.textures.size()));
    }
  }
  for (const TextureImage& tex : scene.textures) {
    if (tex.width <= 0 || tex.height <= 0 ||
        tex.rgb.size() != static_cast<std::size_t>(tex.width) * tex.height * 3) {
      return invalid_argument("texture " + tex.name + ": " + std::to_string(tex.rgb.size()) +
                              " bytes for " + std::to_string(tex.width) + " x " +
                              std::to_string(tex.height) + " RGB");
    }
  }
  return Status::ok();
}

RTCBuildQuality embree_quality(BvhQuality q) {
  switch (q) {
    case BvhQuality::kLow:
      return RTC_BUILD_QUALITY_LOW;
    case BvhQuality::kMedium:
      return RTC_BUILD_QUALITY_MEDIUM;
    case BvhQuality::kHigh:
      return RTC_BUILD_QUALITY_HIGH;
  }
  return RTC_BUILD_QUALITY_MEDIUM;
}

}  // namespace

EmbreeDevice::EmbreeDevice(RTCDevice device, std::unique_ptr<EmbreeErrorLog> log)
    : device_(device), log_(std::move(log)) {}

Result<EmbreeDevice> EmbreeDevice::create(const std::string& config) {
  RTCDevice device = rtcNewDevice(config.c_str());
  if (device == nullptr) {
    // Without a device there is no callback yet: the code of the failed creation is read with
    // a null device.
    return internal_error(std::string("Embree device (\"") + config +
                          "\"): " + EmbreeErrorLog::error_name(rtcGetDeviceError(nullptr)));
  }
  auto log = std::make_unique<EmbreeErrorLog>();
  rtcSetDeviceErrorFunction(device, on_embree_error, log.get());
  return EmbreeDevice(device, std::move(log));
}

EmbreeDevice::EmbreeDevice(EmbreeDevice&& other) noexcept
    : device_(std::exchange(other.device_, nullptr)), log_(std::move(other.log_)) {}

EmbreeDevice& EmbreeDevice::operator=(EmbreeDevice&& other) noexcept {
  if (this != &other) {
    if (device_ != nullptr) rtcReleaseDevice(device_);
    device_ = std::exchange(other.device_, nullptr);
    log_ = std::move(other.log_);
  }
  return *this;
}

EmbreeDevice::~EmbreeDevice() {
  // The log outlives the device's last callback: scenes retain the device, so a scene that
  // outlives this object keeps calling back into a log that would be gone. Detach it first.
  if (device_ != nullptr) {
    rtcSetDeviceErrorFunction(device_, nullptr, nullptr);
    rtcReleaseDevice(device_);
  }
}

Status EmbreeDevice::check(const std::string& what) const {
  const RTCError code = rtcGetDeviceError(device_);
  std::string messages = log_ ? log_->take() : std::string();
  if (code == RTC_ERROR_NONE && messages.empty()) return Status::ok();
  if (messages.empty()) messages = EmbreeErrorLog::error_name(code);
  return internal_error("Embree, " + what + ": " + messages);
}

Result<EmbreeScene> EmbreeScene::build(const EmbreeDevice& device, const TriangleScene& scene,
                                       BvhQuality quality) {
  PANONAV_RETURN_IF_ERROR(check_materials(scene));
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    PANONAV_RETURN_IF_ERROR(check_mesh(scene, scene.meshes[i], i));
  }
  PANONAV_RETURN_IF_ERROR(device.check("before the scene"));
  EmbreeScene out;
  out.flags_holder_ = std::make_unique<std::vector<MeshSurfaceFlags>>(scene.meshes.size());
  out.flags_ = out.flags_holder_->data();
  out.scene_ = rtcNewScene(device.handle());
  if (out.scene_ == nullptr) return device.check("new scene");
  // One frame per scene: a build that is quick and a tree that traces well, nothing dynamic.
  rtcSetSceneBuildQuality(out.scene_, embree_quality(quality));
  rtcSetSceneFlags(out.scene_, RTC_SCENE_FLAG_ROBUST);
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const TriangleMesh& mesh = scene.meshes[m];
    MeshSurfaceFlags& flags = (*out.flags_holder_)[m];
    const std::size_t triangles = mesh.indices.size() / 3;
    flags.glass.resize(triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
      const bool glass = scene.materials[mesh.materials[t]].opacity < 1.0f;
      flags.glass[t] = glass ? 1 : 0;
      flags.any_glass = flags.any_glass || glass;
    }
    if (triangles == 0) continue;
    RTCGeometry geom = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geom == nullptr) return device.check("geometry of mesh " + mesh.name);
    const std::size_t vertices = mesh.positions.size() / 3;
    // Embree may read 16 bytes from the last vertex; its own buffers are padded for that.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    if (vb == nullptr || ib == nullptr) {
      rtcReleaseGeometry(geom);
      return device.check("buffers of mesh " + mesh.name);
    }
    std::memcpy(vb, mesh.positions.data(), mesh.positions.size() * sizeof(float));
    std::memcpy(ib, mesh.indices.data(), mesh.indices.size() * sizeof(unsigned));
    if (flags.any_glass) {
      rtcSetGeometryUserData(geom, &flags);
      rtcSetGeometryIntersectFilterFunction(geom, glass_filter);
      rtcSetGeometryOccludedFilterFunction(geom, glass_filter);
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(out.scene_, geom);
    rtcReleaseGeometry(geom);
    PANONAV_RETURN_IF_ERROR(device.check("mesh " + mesh.name));
    if (out.mesh_of_geometry_.size() <= id) out.mesh_of_geometry_.resize(id + 1, -1);
    out.mesh_of_geometry_[id] = static_cast<int>(m);
    out.triangles_ += triangles;
  }
  rtcCommitScene(out.scene_);
  PANONAV_RETURN_IF_ERROR(device.check("building the BVH"));
  return out;
}

EmbreeScene::EmbreeScene(EmbreeScene&& other) noexcept
    : scene_(std::exchange(other.scene_, nullptr)),
      mesh_of_geometry_(std::move(other.mesh_of_geometry_)),
      flags_holder_(std::move(other.flags_holder_)),
      flags_(std::exchange(other.flags_, nullptr)),
      triangles_(other.triangles_) {}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
  if (this != &other) {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    scene_ = std::exchange(other.scene_, nullptr);
    mesh_of_geometry_ = std::move(other.mesh_of_geometry_);
    flags_holder_ = std::move(other.flags_holder_);
    flags_ = std::exchange(other.flags_, nullptr);
    triangles_ = other.triangles_;
  }
  return *this;
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
}

}  // namespace panonav::scenegen
