// SPDX-License-Identifier: Apache-2.0
#include "assets/obj_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <unordered_map>

#include "assets/text_numbers.hpp"

namespace panonav::scenegen {
namespace {

// Calls `fn(line_number, line)` for each line (\n, \r\n or \r ended) with its comment removed;
// stops at the first error.
template <typename Fn>
Status for_each_line(std::string_view text, Fn&& fn) {
  int number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = start;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    ++number;
    std::string_view line = text.substr(start, end - start);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    PANONAV_RETURN_IF_ERROR(fn(number, line));
    if (end >= text.size()) break;
    start = end + (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
  }
  return Status::ok();
}

std::string quoted(std::string_view line) {
  constexpr std::size_t kMax = 80;
  const std::string_view t = trim(line);
  std::string s = "'";
  for (const char c : t.substr(0, kMax)) s += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  s += t.size() > kMax ? "...'" : "'";
  return s;
}

Status line_error(const std::string& file, int line, const std::string& what,
                  std::string_view text) {
  return invalid_argument(file + ":" + std::to_string(line) + ": " + what + " in " + quoted(text));
}

// Reads words[1..] as `count` numbers, or up to `optional_extra` more, into out[0..stored):
// the first `stored` of them are kept, the rest only checked.
bool read_floats(const std::vector<std::string_view>& words, std::size_t count,
                 std::size_t optional_extra, float* out, std::size_t stored) {
  if (words.size() < count + 1 || words.size() > count + 1 + optional_extra) return false;
  for (std::size_t i = 1; i < words.size(); ++i) {
    const std::optional<double> v = parse_double(words[i]);
    if (!v || std::abs(*v) > std::numeric_limits<float>::max()) return false;
    if (i <= stored) out[i - 1] = static_cast<float>(*v);
  }
  return true;
}

// An OBJ index (1-based, or negative counting back from the last element so far) as a 0-based
// index below `count`.
std::optional<std::uint32_t> resolve_index(std::string_view word, std::size_t count) {
  const std::optional<std::int64_t> i = parse_int(word);
  if (!i || *i == 0) return std::nullopt;
  const std::int64_t n = static_cast<std::int64_t>(count);
  const std::int64_t r = *i > 0 ? *i - 1 : n + *i;
  if (r < 0 || r >= n) return std::nullopt;
  return static_cast<std::uint32_t>(r);
}

struct Corner {
  std::uint32_t position = 0;
  std::int32_t uv = -1;
};

// "v", "v/vt", "v//vn" or "v/vt/vn".
std::optional<Corner> parse_corner(std::string_view word, const ObjModel& m,
                                   std::size_t normal_count) {
  std::string_view parts[3];
  std::size_t n = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= word.size(); ++i) {
    if (i < word.size() && word[i] != '/') continue;
    if (n == 3) return std::nullopt;
    parts[n++] = word.substr(start, i - start);
    start = i + 1;
  }
  Corner c;
  const std::optional<std::uint32_t> v = resolve_index(parts[0], m.positions.size() / 3);
  if (!v) return std::nullopt;
  c.position = *v;
  if (n >= 2 && !parts[1].empty()) {
    const std::optional<std::uint32_t> t = resolve_index(parts[1], m.uvs.size() / 2);
    if (!t) return std::nullopt;
    c.uv = static_cast<std::int32_t>(*t);
  }
  if (n == 3 && !parts[2].empty() && !resolve_index(parts[2], normal_count)) return std::nullopt;
  // "1/" and "1//" name a coordinate and then leave it out.
  if ((n == 2 && parts[1].empty()) || (n == 3 && parts[1].empty() && parts[2].empty())) {
    return std::nullopt;
  }
  return c;
}

// Statements with no bearing on a furniture model's triangles and materials.
bool ignored_obj_statement(std::string_view w) {
  static constexpr std::string_view kIgnored[] = {
      "s",    "g",     "o",        "mg",       "p",          "vp",        "usemap", "maplib",
      "lod",  "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "cstype", "deg",
      "bmat", "step",  "curv",     "curv2",    "surf",       "parm",      "trim",   "hole",
      "scrv", "sp",    "end",      "con",      "call",       "csh"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), w) != std::end(kIgnored);
}

}  // namespace

Result<ObjModel> parse_obj(std::string_view text, const std::string& name) {
  ObjModel m;
  std::size_t normal_count = 0;
  std::int64_t material = -1;  // -1 until the first face without usemtl needs ""
  std::unordered_map<std::string, std::uint32_t> material_index;
  std::vector<Corner> polygon;
  auto material_id = [&](const std::string& mtl) {
    const auto [it, added] =
        material_index.emplace(mtl, static_cast<std::uint32_t>(m.material_names.size()));
    if (added) m.material_names.push_back(mtl);
    return it->second;
  };

  const Status st = for_each_line(text, [&](int number, std::string_view line) -> Status {
    const std::vector<std::string_view> w = split_words(line);
    if (w.empty()) return Status::ok();
    const std::string_view key = w[0];
    if (key == "v") {
      float xyz[3];
      // x y z, optionally w or an r g b vertex colour.
      if (!read_floats(w, 3, 3, xyz, 3)) return line_error(name, number, "bad vertex", line);
      m.positions.insert(m.positions.end(), xyz, xyz + 3);
    } else if (key == "vt") {
      float uv[2] = {0.0f, 0.0f};
      if (!read_floats(w, 1, 2, uv, 2)) return line_error(name, number, "bad texture vertex", line);
      m.uvs.insert(m.uvs.end(), uv, uv + 2);
    } else if (key == "vn") {
      float n[3];
      if (!read_floats(w, 3, 0, n, 3)) return line_error(name, number, "bad normal", line);
      ++normal_count;
    } else if (key == "f") {
      if (w.size() < 3) return line_error(name, number, "face with fewer than 2 vertices", line);
      polygon.clear();
      for (std::size_t i = 1; i < w.size(); ++i) {
        const std::optional<Corner> c = parse_corner(w[i], m, normal_count);
        if (!c) {
          return line_error(name, number,
                            "bad or out-of-range vertex reference '" + std::string(w[i]) + "'",
                            line);
        }
        polygon.push_back(*c);
      }
      // A two-vertex face is an edge some exporters write: no triangle, but, like a line,
      // it counts in the model's bounds.
      if (polygon.size() == 2) {
        m.line_positions.push_back(polygon[0].position);
        m.line_positions.push_back(polygon[1].position);
        return Status::ok();
      }
      if (material < 0) material = material_id("");
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
        for (const Corner& c : {polygon[0], polygon[i], polygon[i + 1]}) {
          m.corner_positions.push_back(c.position);
          m.corner_uvs.push_back(c.uv);
        }
        m.triangle_materials.push_back(static_cast<std::uint32_t>(material));
      }
    } else if (key == "l") {
      if (w.size() < 3) return line_error(name, number, "line with fewer than 2 vertices", line);
      for (std::size_t i = 1; i < w.size(); ++i) {
        const std::optional<Corner> c = parse_corner(w[i], m, normal_count);
        if (!c) return line_error(name, number, "bad or out-of-range vertex reference", line);
        m.line_positions.push_back(c->position);
      }
    } else if (key == "usemtl") {
      // Material names may contain blanks: the rest of the line is the name.
      const std::string_view rest = trim(line.substr(line.find("usemtl") + 6));
      if (rest.empty()) return line_error(name, number, "usemtl without a name", line);
      material = material_id(std::string(rest));
    } else if (key == "mtllib") {
      const std::string_view rest = trim(line.substr(line.find("mtllib") + 6));
      if (rest.empty()) return line_error(name, number, "mtllib without a file", line);
      m.mtllibs.emplace_back(rest);
    } else if (!ignored_obj_statement(key)) {
      return line_error(name, number, "unknown statement '" + std::string(key) + "'", line);
    }
    return Status::ok();
  });
  if (!st.is_ok()) return st;
  if (m.positions.size() / 3 > std::numeric_limits<std::int32_t>::max()) {
    return invalid_argument(name + ": too many vertices");
  }
  return m;
}

namespace {

// map_Kd's options (the MTL specification's list) and how many values each takes; -o, -s and
// -t take one to three numbers.
int map_option_arguments(std::string_view option) {
  if (option == "-blendu" || option == "-blendv" || option == "-cc" || option == "-clamp" ||
      option == "-bm" || option == "-boost" || option == "-texres" || option == "-imfchan" ||
      option == "-type") {
    return 1;
  }
  if (option == "-mm") return 2;
  if (option == "-o" || option == "-s" || option == "-t") return 3;
  return -1;
}

// The file of a map_* statement: what follows the options, blanks inside kept (the catalogues
// have Windows paths such as "C:/Documents and Settings/...").
std::optional<std::string> map_file(std::string_view args) {
  args = trim(args);
  while (!args.empty() && args.front() == '-') {
    std::size_t end = 0;
    while (end < args.size() && !is_space(args[end])) ++end;
    const std::string_view option = args.substr(0, end);
    const int n = map_option_arguments(option);
    if (n < 0) return std::nullopt;
    args = trim(args.substr(end));
    for (int i = 0; i < n && !args.empty(); ++i) {
      std::size_t e = 0;
      while (e < args.size() && !is_space(args[e])) ++e;
      // -o/-s/-t: the second and third values are optional, so stop at a non-number.
      if (i > 0 && n == 3 && !parse_double(args.substr(0, e))) break;
      args = trim(args.substr(e));
    }
  }
  if (args.empty()) return std::nullopt;
  return std::string(args);
}

bool ignored_mtl_statement(std::string_view w) {
  static constexpr std::string_view kIgnored[] = {
      "Ka",       "Tf",       "Ni",       "sharpness", "map_Ka",   "map_Ks", "map_Ns", "map_d",
      "map_Ke",   "map_Bump", "map_bump", "bump",      "map_Disp", "disp",   "decal",  "refl",
      "map_refl", "map_aat",  "Pr",       "Pm",        "Ps",       "Pc",     "Pcr",    "aniso",
      "anisor",   "norm",     "map_Pr",   "map_Pm",    "map_Ps"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), w) != std::end(kIgnored);
}

bool read_colour(const std::vector<std::string_view>& w, std::array<float, 3>& out) {
  float rgb[3];
  // "Kd r" alone means grey r; spectral and xyz forms are not used by the catalogues.
  if (w.size() == 2 && read_floats(w, 1, 0, rgb, 1)) {
    out = {rgb[0], rgb[0], rgb[0]};
  } else if (read_floats(w, 3, 0, rgb, 3)) {
    out = {rgb[0], rgb[1], rgb[2]};
  } else {
    return false;
  }
  return std::all_of(out.begin(), out.end(), [](float v) { return v >= 0.0f; });
}

}  // namespace

Result<std::vector<MtlMaterial>> parse_mtl(std::string_view text, const std::string& name) {
  std::vector<MtlMaterial> materials;
  const Status st = for_each_line(text, [&](int number, std::string_view line) -> Status {
    const std::vector<std::string_view> w = split_words(line);
    if (w.empty()) return Status::ok();
    const std::string_view key = w[0];
    if (key == "newmtl") {
      const std::string_view rest = trim(line.substr(line.find("newmtl") + 6));
      if (rest.empty()) return line_error(name, number, "newmtl without a name", line);
      materials.emplace_back().name = std::string(rest);
      return Status::ok();
    }
    if (ignored_mtl_statement(key)) return Status::ok();
    // A statement before the first newmtl belongs to no material: it is checked, then dropped
    // (a hand-edited catalogue MTL has one).
    MtlMaterial orphan;
    MtlMaterial& mat = materials.empty() ? orphan : materials.back();
    float v = 0.0f;
    if (key == "Kd" || key == "Ks" || key == "Ke") {
      std::array<float, 3>& c = key == "Kd"   ? mat.diffuse
                                : key == "Ks" ? mat.specular
                                              : mat.emission;
      if (!read_colour(w, c)) return line_error(name, number, "bad colour", line);
    } else if (key == "Ns") {
      if (!read_floats(w, 1, 0, &v, 1) || v < 0.0f) return line_error(name, number, "bad Ns", line);
      mat.shininess = v;
    } else if (key == "d" || key == "Tr") {
      // "d -halo f" is a variant of d; the halo is ignored.
      std::vector<std::string_view> ws = w;
      if (ws.size() == 3 && ws[1] == "-halo") ws.erase(ws.begin() + 1);
      if (!read_floats(ws, 1, 0, &v, 1) || v < 0.0f || v > 1.0f) {
        return line_error(name, number, "bad opacity", line);
      }
      mat.opacity = key == "d" ? v : 1.0f - v;
    } else if (key == "illum") {
      const std::optional<std::int64_t> i = w.size() == 2 ? parse_int(w[1]) : std::nullopt;
      if (!i || *i < 0 || *i > 10) return line_error(name, number, "bad illum", line);
      mat.illum = static_cast<int>(*i);
    } else if (key == "map_Kd") {
      const std::optional<std::string> file = map_file(line.substr(line.find("map_Kd") + 6));
      if (!file) return line_error(name, number, "bad map_Kd", line);
      mat.diffuse_map = *file;
    } else {
      return line_error(name, number, "unknown statement '" + std::string(key) + "'", line);
    }
    return Status::ok();
  });
  if (!st.is_ok()) return st;
  return materials;
}

const MtlMaterial* find_material(const std::vector<MtlMaterial>& materials,
                                 const std::string& name) {
  for (auto it = materials.rbegin(); it != materials.rend(); ++it) {
    if (it->name == name) return &*it;
  }
  return nullptr;
}

}  // namespace panonav::scenegen
