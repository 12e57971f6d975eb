// SPDX-License-Identifier: Apache-2.0
// yaml-cpp builds the document tree (and throws on syntax errors, caught here at the boundary);
// everything after that is our own strict walk: every mapping is checked against its list of
// keys, every scalar against its type and range, and each message names the key's path.
#include <yaml-cpp/yaml.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "app/daemon_config.hpp"
#include "app/daemon_config_numbers.hpp"
#include "base/file_io.hpp"
#include "nav/footprint.hpp"
#include "nav/free_space_keys.hpp"
#include "panonav/sectors.hpp"
#include "panonav_can.h"

namespace panonav::app {
namespace {

// " (why)" after a refusal's message, when there is a reason to give.
std::string because(const char* why) {
  return why[0] == '\0' ? std::string() : std::string(" (") + why + ")";
}

std::string shown(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "nothing";
  return "\"" + n.Scalar() + "\"";
}

// One mapping of the document with the dotted path that leads to it.
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {}

  // Refuses keys outside `allowed` and repeated keys; must run before the getters.
  Status check_keys(std::initializer_list<const char*> allowed) const {
    return check_keys(std::vector<const char*>(allowed));
  }
  Status check_keys(const std::vector<const char*>& allowed) const {
    if (!node_.IsMap()) return error("", "expected a mapping of keys, got " + shown(node_));
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        return error(key, "unknown key (expected one of: " + list + ")");
      }
      if (!seen.insert(key).second) return error(key, "repeated key");
    }
    return Status::ok();
  }

  bool has(const char* key) const { return node_.IsMap() && node_[key].IsDefined(); }
  YAML::Node get(const char* key) const { return node_[key]; }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : key.empty() ? path_ : path_ + "." + key;
  }
  Status error(const std::string& key, const std::string& what) const {
    const std::string where = key_path(key);
    return invalid_argument(where.empty() ? what : where + ": " + what);
  }

  Status integer(const char* key, long long lo, long long hi, bool hex, long long* out) const {
    if (!has(key)) return Status::ok();
    const YAML::Node n = get(key);
    const std::string range =
        hex ? fmt_hex(lo) + ".." + fmt_hex(hi) : std::to_string(lo) + ".." + std::to_string(hi);
    const std::string want = "expected an integer " + range + ", got " + shown(n);
    if (!n.IsScalar()) return error(key, want);
    const ParsedInteger v = parse_config_integer(n.Scalar(), hex);
    if (!v.ok || v.value < lo || v.value > hi) return error(key, want + because(v.why));
    *out = v.value;
    return Status::ok();
  }
  template <typename T>
  Status integer(const char* key, long long lo, long long hi, T* out, bool hex = false) const {
    long long v = static_cast<long long>(*out);
    PANONAV_RETURN_IF_ERROR(integer(key, lo, hi, hex, &v));
    *out = static_cast<T>(v);
    return Status::ok();
  }

  // A finite number in [lo, hi] (or (lo, hi] when lo_open).
  Status number(const char* key, double lo, double hi, bool lo_open, double* out) const {
    if (!has(key)) return Status::ok();
    const YAML::Node n = get(key);
    char range[96];
    std::snprintf(range, sizeof range, "%s%g..%g", lo_open ? "above " : "", lo, hi);
    const std::string want = std::string("expected a number ") + range + ", got " + shown(n);
    if (!n.IsScalar()) return error(key, want);
    const ParsedNumber v = parse_config_number(n.Scalar());
    if (!v.ok || v.value < lo || v.value > hi || (lo_open && v.value == lo)) {
      return error(key, want + because(v.why));
    }
    *out = v.value;
    return Status::ok();
  }
  Status number(const char* key, double lo, double hi, bool lo_open, float* out,
                float scale = 1.0f) const {
    double v = static_cast<double>(*out / scale);
    PANONAV_RETURN_IF_ERROR(number(key, lo, hi, lo_open, &v));
    *out = static_cast<float>(v) * scale;
    return Status::ok();
  }

  Status boolean(const char* key, bool* out) const {
    if (!has(key)) return Status::ok();
    const YAML::Node n = get(key);
    if (n.IsScalar() && n.Scalar() == "true") {
      *out = true;
    } else if (n.IsScalar() && n.Scalar() == "false") {
      *out = false;
    } else {
      return error(key, "expected true or false, got " + shown(n));
    }
    return Status::ok();
  }

  Status text(const char* key, bool allow_empty, std::string* out) const {
    if (!has(key)) return Status::ok();
    const YAML::Node n = get(key);
    if (!n.IsScalar() || (!allow_empty && n.Scalar().empty())) {
      return error(key, std::string("expected a ") + (allow_empty ? "" : "non-empty ") +
                            "string, got " + shown(n));
    }
    *out = n.Scalar();
    return Status::ok();
  }

  // One of `names`; *index gets its position.
  Status choice(const char* key, std::initializer_list<const char*> names, int* index) const {
    if (!has(key)) return Status::ok();
    const YAML::Node n = get(key);
    std::string list;
    int i = 0;
    for (const char* name : names) {
      if (n.IsScalar() && n.Scalar() == name) {
        *index = i;
        return Status::ok();
      }
      list += std::string(list.empty() ? "" : ", ") + name;
      ++i;
    }
    return error(key, "expected one of " + list + ", got " + shown(n));
  }

 private:
  static std::string fmt_hex(long long v) {
    char b[32];
    std::snprintf(b, sizeof b, "0x%llX", v);
    return b;
  }

  YAML::Node node_;
  std::string path_;
};

Status parse_camera(const Section& s, CameraConfig& c) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"backend", "device", "format", "width", "height", "buffers",
                                        "timeout_ms", "loop", "pacing", "fps", "filter"}));
  int backend = static_cast<int>(c.backend);
  PANONAV_RETURN_IF_ERROR(
      s.choice("backend", {"v4l2", "libcamera", "replay", "recording"}, &backend));
  c.backend = static_cast<CameraBackend>(backend);
  PANONAV_RETURN_IF_ERROR(s.text("device", c.backend == CameraBackend::kLibcamera, &c.device));
  int format = static_cast<int>(c.format) - 1;
  PANONAV_RETURN_IF_ERROR(s.choice("format", {"rgb24", "yuyv", "nv12", "mjpeg"}, &format));
  c.format = static_cast<PixelFormat>(format + 1);
  PANONAV_RETURN_IF_ERROR(s.integer("width", 16, 16384, &c.width));
  PANONAV_RETURN_IF_ERROR(s.integer("height", 8, 16384, &c.height));
  PANONAV_RETURN_IF_ERROR(s.integer("buffers", 2, 32, &c.buffers));
  PANONAV_RETURN_IF_ERROR(s.integer("timeout_ms", 1, 60000, &c.timeout_ms));
  PANONAV_RETURN_IF_ERROR(s.boolean("loop", &c.loop));
  int pacing = c.realtime_pacing ? 0 : 1;
  PANONAV_RETURN_IF_ERROR(s.choice("pacing", {"realtime", "fastest"}, &pacing));
  c.realtime_pacing = pacing == 0;
  PANONAV_RETURN_IF_ERROR(s.number("fps", 0.0, 1000.0, true, &c.fps));
  int filter = static_cast<int>(c.filter);
  PANONAV_RETURN_IF_ERROR(s.choice("filter", {"auto", "area", "bilinear", "bicubic"}, &filter));
  c.filter = static_cast<vision::PreprocessFilter>(filter);
  return Status::ok();
}

Status parse_model(const Section& s, ModelConfig& m) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"path", "threads", "precision", "isa"}));
  PANONAV_RETURN_IF_ERROR(s.text("path", false, &m.path));
  PANONAV_RETURN_IF_ERROR(s.integer("threads", 1, 256, &m.threads));
  int precision = m.precision == Precision::kInt8 ? 1 : 0;
  PANONAV_RETURN_IF_ERROR(s.choice("precision", {"fp32", "int8"}, &precision));
  m.precision = precision == 1 ? Precision::kInt8 : Precision::kFp32;
  int isa = m.isa ? static_cast<int>(*m.isa) + 1 : 0;
  PANONAV_RETURN_IF_ERROR(s.choice("isa", {"", "scalar", "avx2", "avx512", "neon"}, &isa));
  // The choices after "" are the Isa values in their declaration order (panonav/isa.hpp).
  m.isa = isa == 0 ? std::optional<Isa>() : std::optional<Isa>(static_cast<Isa>(isa - 1));
  return Status::ok();
}

// The keys of nav::free_space_keys() that live in YAML section `section`, read with this file's
// syntax but the table's names, limits and units, so the `--config` key file and the daemon
// agree on every option (issue 17).
Status parse_free_space_keys(const Section& s, const char* section, nav::FreeSpaceOptions& o);

Status parse_mount(const Section& s, nav::FreeSpaceOptions& o) {
  return parse_free_space_keys(s, "mount", o);
}

Status parse_footprint(const Section& s, nav::Footprint& fp) {
  if (!s.has("footprint")) return Status::ok();
  const YAML::Node n = s.get("footprint");
  const std::string want = "expected a list of 3.." + std::to_string(nav::Footprint::kMaxVertices) +
                           " [x, y] points in metres";
  if (!n.IsSequence() || n.size() < 3 || n.size() > nav::Footprint::kMaxVertices) {
    return s.error("footprint", want + ", got " + shown(n));
  }
  fp.count = static_cast<int>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "footprint[" + std::to_string(i) + "]";
    const YAML::Node p = n[i];
    if (!p.IsSequence() || p.size() != 2 || !p[0].IsScalar() || !p[1].IsScalar()) {
      return s.error(key, "expected [x, y], got " + shown(p));
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string& t = p[k].Scalar();
      const ParsedNumber v = parse_config_number(t);
      if (!v.ok || std::fabs(v.value) > 10.0) {
        return s.error(key, "expected a number -10..10, got \"" + t + "\"" + because(v.why));
      }
      fp.xy[i][k] = static_cast<float>(v.value);
    }
  }
  const Status v = nav::validate_footprint(fp);
  if (!v.is_ok()) return s.error("footprint", v.message());
  return Status::ok();
}

Status parse_free_space_keys(const Section& s, const char* section, nav::FreeSpaceOptions& o) {
  std::vector<const char*> allowed;
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    if (std::string_view(k.yaml_section) == section) allowed.push_back(k.yaml_name);
  }
  PANONAV_RETURN_IF_ERROR(s.check_keys(allowed));
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    if (std::string_view(k.yaml_section) != section || !s.has(k.yaml_name)) continue;
    double v = 0.0;
    switch (k.type) {
      case nav::KeyType::kNumber:
        PANONAV_RETURN_IF_ERROR(s.number(k.yaml_name, k.lo, k.hi, k.lo_open, &v));
        break;
      case nav::KeyType::kInteger:
      case nav::KeyType::kLabel: {
        long long i = 0;
        PANONAV_RETURN_IF_ERROR(
            s.integer(k.yaml_name, static_cast<long long>(k.lo), static_cast<long long>(k.hi), &i));
        v = static_cast<double>(i);
        break;
      }
      case nav::KeyType::kFootprint:
        PANONAV_RETURN_IF_ERROR(parse_footprint(s, o.footprint));
        continue;
      case nav::KeyType::kPath:
        // Empty is the default, no mask image, so the shipped example can list the key.
        PANONAV_RETURN_IF_ERROR(s.text(k.yaml_name, true, &o.self_mask_image));
        continue;
    }
    // The same check the key file makes (the getters above already enforce it).
    if (!nav::free_space_key_in_range(k, v)) {
      return s.error(k.yaml_name, "expected " + nav::free_space_key_range(k));
    }
    nav::set_free_space_key(k, v, o);
  }
  return Status::ok();
}

Status parse_sectors(const Section& s, nav::FreeSpaceOptions& o) {
  PANONAV_RETURN_IF_ERROR(parse_free_space_keys(s, "sectors", o));
  if (o.robot_height_m <= o.min_obstacle_height_m) {
    return s.error("robot_height_m", "must be greater than min_obstacle_height_m");
  }
  if (o.floor_label == o.ceiling_label) {
    return s.error("ceiling_label", "must differ from floor_label");
  }
  if (o.boundary_bridge_px < o.boundary_gap_px) {
    return s.error("boundary_bridge", "must be at least boundary_gap");
  }
  return Status::ok();
}

Status parse_can(const Section& s, CanConfig& c) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"backend", "interface", "log_path", "base_id", "fd",
                                        "queue_frames", "tx_timeout_ms", "status_hz"}));
  int backend = static_cast<int>(c.backend);
  PANONAV_RETURN_IF_ERROR(s.choice("backend", {"socketcan", "log"}, &backend));
  c.backend = static_cast<CanBackend>(backend);
  PANONAV_RETURN_IF_ERROR(s.text("interface", false, &c.interface));
  if (c.interface.size() > 15) return s.error("interface", "longer than 15 characters");
  PANONAV_RETURN_IF_ERROR(s.text("log_path", false, &c.log_path));
  // The last ID of the block (base + 3) must still be an 11-bit ID.
  PANONAV_RETURN_IF_ERROR(
      s.integer("base_id", 0, 0x7FF - (PANONAV_CAN_MSG_COUNT - 1), &c.base_id, true));
  PANONAV_RETURN_IF_ERROR(s.boolean("fd", &c.fd));
  PANONAV_RETURN_IF_ERROR(s.integer("queue_frames", 16, 65536, &c.queue_frames));
  PANONAV_RETURN_IF_ERROR(s.integer("tx_timeout_ms", 0, 10000, &c.tx_timeout_ms));
  PANONAV_RETURN_IF_ERROR(s.number("status_hz", 0.0, 1000.0, true, &c.status_hz));
  if (c.backend == CanBackend::kLog && c.log_path.empty()) {
    return s.error("log_path", "required with backend log");
  }
  return Status::ok();
}

Status parse_health(const Section& s, HealthConfig& h) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"latency_budget_ms", "stall_ms"}));
  PANONAV_RETURN_IF_ERROR(s.integer("latency_budget_ms", 0, 60000, &h.latency_budget_ms));
  PANONAV_RETURN_IF_ERROR(s.integer("stall_ms", 10, 600000, &h.stall_ms));
  return Status::ok();
}

Status parse_logging(const Section& s, LoggingConfig& l) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"stats_period_s"}));
  return s.number("stats_period_s", 0.0, 86400.0, false, &l.stats_period_s);
}

Status parse_realtime(const Section& s, RealtimeConfig& r) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"mlockall", "sched_fifo_priority", "cpu_affinity"}));
  PANONAV_RETURN_IF_ERROR(s.boolean("mlockall", &r.mlockall));
  PANONAV_RETURN_IF_ERROR(s.integer("sched_fifo_priority", 0, 99, &r.sched_fifo_priority));
  if (!s.has("cpu_affinity")) return Status::ok();
  const YAML::Node n = s.get("cpu_affinity");
  if (!n.IsSequence() || n.size() == 0) {
    return s.error("cpu_affinity", "expected a non-empty list of CPU numbers, got " + shown(n));
  }
  r.cpu_affinity.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node c = n[i];
    const std::string key = "cpu_affinity[" + std::to_string(i) + "]";
    const ParsedInteger v = parse_config_integer(c.IsScalar() ? c.Scalar() : "", false);
    if (!c.IsScalar() || !v.ok || v.value < 0 || v.value > 1023) {
      return s.error(key, "expected a CPU number 0..1023, got " + shown(c) + because(v.why));
    }
    r.cpu_affinity.push_back(static_cast<int>(v.value));
  }
  return Status::ok();
}

// "HOST:PORT" or "[V6]:PORT".
Status parse_listen(const Section& s, WebConfig& w) {
  std::string listen = w.host + ":" + std::to_string(w.port);
  PANONAV_RETURN_IF_ERROR(s.text("listen", false, &listen));
  const std::size_t colon = listen.rfind(':');
  std::string host = colon == std::string::npos ? "" : listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  const ParsedInteger port =
      parse_config_integer(colon == std::string::npos ? "" : listen.substr(colon + 1), false);
  if (host.empty() || !port.ok || port.value < 1 || port.value > 65535) {
    return s.error("listen", "expected HOST:PORT with a port 1..65535, got \"" + listen + "\"");
  }
  w.host = host;
  w.port = static_cast<int>(port.value);
  return Status::ok();
}

Status parse_web(const Section& s, WebConfig& w) {
  PANONAV_RETURN_IF_ERROR(s.check_keys({"enabled", "listen", "token", "max_fps", "jpeg_quality"}));
  PANONAV_RETURN_IF_ERROR(s.boolean("enabled", &w.enabled));
  PANONAV_RETURN_IF_ERROR(parse_listen(s, w));
  PANONAV_RETURN_IF_ERROR(s.text("token", true, &w.token));
  PANONAV_RETURN_IF_ERROR(s.number("max_fps", 0.0, 60.0, true, &w.max_fps));
  PANONAV_RETURN_IF_ERROR(s.integer("jpeg_quality", 1, 100, &w.jpeg_quality));
  if (w.enabled && w.token.empty() && !is_loopback_host(w.host)) {
    return s.error("token", "required to listen on " + w.host +
                                ", which is not a loopback address (the view shows the camera)");
  }
  if (!w.token.empty() && w.token.size() < 16) {
    return s.error("token", "shorter than 16 characters");
  }
  return Status::ok();
}

Status parse_root(const YAML::Node& root, DaemonConfig& c) {
  if (root.IsNull()) return Status::ok();  // an empty file: every default
  const Section top(root, "");
  PANONAV_RETURN_IF_ERROR(top.check_keys(
      {"camera", "model", "mount", "sectors", "can", "health", "logging", "realtime", "web"}));
  struct Part {
    const char* key;
    Status (*parse)(const Section&, DaemonConfig&);
  };
  const Part parts[] = {
      {"camera", [](const Section& s, DaemonConfig& d) { return parse_camera(s, d.camera); }},
      {"model", [](const Section& s, DaemonConfig& d) { return parse_model(s, d.model); }},
      {"mount", [](const Section& s, DaemonConfig& d) { return parse_mount(s, d.free_space); }},
      {"sectors", [](const Section& s, DaemonConfig& d) { return parse_sectors(s, d.free_space); }},
      {"can", [](const Section& s, DaemonConfig& d) { return parse_can(s, d.can); }},
      {"health", [](const Section& s, DaemonConfig& d) { return parse_health(s, d.health); }},
      {"logging", [](const Section& s, DaemonConfig& d) { return parse_logging(s, d.logging); }},
      {"realtime", [](const Section& s, DaemonConfig& d) { return parse_realtime(s, d.realtime); }},
      {"web", [](const Section& s, DaemonConfig& d) { return parse_web(s, d.web); }},
  };
  for (const Part& p : parts) {
    if (top.has(p.key)) PANONAV_RETURN_IF_ERROR(p.parse(Section(root[p.key], p.key), c));
  }
  // The section checks above name the key; this is the backstop for rules across sections.
  const Status v = nav::validate(c.free_space);
  if (!v.is_ok()) return invalid_argument("sectors: " + v.message());
  return Status::ok();
}

}  // namespace

bool daemon_config_available() {
  return true;
}

Result<DaemonConfig> parse_daemon_config(std::string_view text, const std::string& name) {
  DaemonConfig config;
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    const Status s = parse_root(root, config);
    if (!s.is_ok()) return Status(s.code(), name + ": " + s.message());
  } catch (const YAML::Exception& e) {
    // Marks count from 0; editors count lines and columns from 1.
    return invalid_argument(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  return config;
}

Result<DaemonConfig> read_daemon_config(const std::string& path) {
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes,
                           read_input_file(path, kMaxDaemonConfigBytes));
  return parse_daemon_config(
      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

}  // namespace panonav::app
