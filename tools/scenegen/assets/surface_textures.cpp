// SPDX-License-Identifier: Apache-2.0
#include "assets/surface_textures.hpp"

#include <array>
#include <filesystem>
#include <set>
#include <string_view>

#include "assets/gimp_pattern.hpp"
#include "assets/java_properties.hpp"
#include "assets/text_numbers.hpp"
#include "assets/texture_resample.hpp"
#include "codecs/file_bytes.hpp"
#include "codecs/image_file.hpp"

namespace panonav::scenegen {
namespace {

constexpr unsigned kFloorBit = 1u << static_cast<unsigned>(SurfaceKind::kFloor);
constexpr unsigned kWallBit = 1u << static_cast<unsigned>(SurfaceKind::kWall);
constexpr unsigned kCeilingBit = 1u << static_cast<unsigned>(SurfaceKind::kCeiling);
constexpr unsigned kSkyBit = 1u << static_cast<unsigned>(SurfaceKind::kSky);

constexpr const char* kJarCatalogue = "com/eteks/sweethome3d/io/DefaultTexturesCatalog.properties";
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{32} << 20;

// SH3D's textures that belong outdoors, by image file name.
constexpr std::array<std::string_view, 4> kOutdoorImages = {"grass.jpg", "pebbles.jpg",
                                                            "boxTree.jpg", "pavingStone.jpg"};
// SH3D has no ceiling category; its roughcast (a plain rendered finish) makes a ceiling too.
constexpr std::string_view kCeilingToo = "roughcast.jpg";

struct PatternRow {
  std::string_view file;  // under the patterns folder
  unsigned kinds;
  double size_m;  // one repeat, by eye: a parquet block, a few courses of bricks
};

// The GIMP patterns that look like a room's surfaces; the others (food, water, leopard skin,
// the abstract "Legacy" set) are left out.
constexpr std::array<PatternRow, 24> kPatterns = {{
    {"Wood/parque1.pat", kFloorBit, 0.6},
    {"Wood/parque2.pat", kFloorBit, 0.6},
    {"Wood/parque3.pat", kFloorBit, 0.5},
    {"Wood/pine.pat", kFloorBit, 0.4},
    {"Wood/wood1.pat", kFloorBit, 0.5},
    {"Wood/wood3.pat", kFloorBit, 0.3},
    {"Wood/wood4.pat", kFloorBit, 0.3},
    {"Wood/wood5.pat", kFloorBit, 0.5},
    {"Stone/marble2.pat", kFloorBit, 0.8},
    {"Stone/marble3.pat", kFloorBit, 0.6},
    {"Stone/granite1.pat", kFloorBit, 0.5},
    {"Stone/slate.pat", kFloorBit, 0.6},
    {"Stone/pink_marble.pat", kFloorBit, 0.6},
    {"Fabric/burlap.pat", kFloorBit, 0.3},
    {"Stone/brick.pat", kWallBit, 0.6},
    {"Stone/rock.pat", kWallBit, 0.8},
    {"Stone/marble1.pat", kWallBit, 0.6},
    {"Wood/wood2.pat", kWallBit, 0.6},
    {"Wood/corkboard.pat", kWallBit, 0.4},
    {"Stone/cracked.pat", kWallBit | kCeilingBit, 1.0},
    {"Paper/paper.pat", kWallBit | kCeilingBit, 0.5},
    {"Paper/crinklepaper.pat", kWallBit | kCeilingBit, 0.6},
    {"Legacy/fibers.pat", kWallBit | kCeilingBit, 0.4},
    {"Sky/sky.pat", kSkyBit, 1.0},
}};

std::string file_name(const std::string& path) {
  return path.substr(path.rfind('/') + 1);
}

Status add_jar_textures(const ZipArchive& jar, std::vector<SurfaceTextureInfo>& out) {
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                           jar.read(kJarCatalogue, std::uint64_t{1} << 20));
  PANONAV_ASSIGN_OR_RETURN(const JavaProperties props,
                           parse_java_properties(bytes, jar.path() + "!" + kJarCatalogue));
  const std::string* license = props.find("license");
  std::set<int> numbers;
  for (const auto& [key, value] : props.values) {
    if (key.rfind("image#", 0) != 0) continue;
    const std::optional<std::int64_t> n = parse_int(std::string_view(key).substr(6));
    if (n && *n > 0 && *n < 100000) numbers.insert(static_cast<int>(*n));
  }
  for (const int n : numbers) {
    std::string s = "#";
    s += std::to_string(n);
    const std::string* category = props.find("category" + s);
    const std::string* image = props.find("image" + s);
    const std::string* width = props.find("width" + s);
    const std::string* height = props.find("height" + s);
    if (category == nullptr || image == nullptr || width == nullptr || height == nullptr) continue;
    SurfaceTextureInfo t;
    t.kinds = *category == "Floor"  ? kFloorBit
              : *category == "Wall" ? kWallBit
              : *category == "Sky"  ? kSkyBit
                                    : 0u;
    std::string entry = *image;
    if (!entry.empty() && entry.front() == '/') entry.erase(0, 1);
    const std::string base = file_name(entry);
    bool outdoor = false;
    for (const std::string_view o : kOutdoorImages) outdoor = outdoor || base == o;
    if (base == kCeilingToo) t.kinds |= kCeilingBit;
    const std::optional<double> w = parse_double(trim(*width));
    const std::optional<double> h = parse_double(trim(*height));
    if (t.kinds == 0 || outdoor || !w || !h || *w <= 0 || *h <= 0 || !jar.contains(entry)) {
      continue;
    }
    const std::string* name = props.find("name" + s);
    const std::string* creator = props.find("creator" + s);
    t.name = name != nullptr ? *name : base;
    t.creator = creator != nullptr ? *creator : std::string();
    t.license = license != nullptr ? *license : std::string();
    t.width_m = *w / 100.0;  // centimetres in the catalogue
    t.height_m = *h / 100.0;
    t.in_jar = true;
    t.entry = entry;
    t.source = jar.path() + "!" + entry;
    out.push_back(std::move(t));
  }
  return Status::ok();
}

}  // namespace

Result<std::vector<SurfaceTextureInfo>> list_surface_textures(const ZipArchive* jar,
                                                              const std::string& gimp_patterns) {
  std::vector<SurfaceTextureInfo> out;
  if (jar != nullptr) PANONAV_RETURN_IF_ERROR(add_jar_textures(*jar, out));
  if (gimp_patterns.empty()) return out;
  for (const PatternRow& row : kPatterns) {
    const std::string path = gimp_patterns + "/" + std::string(row.file);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    SurfaceTextureInfo t;
    t.name = std::string(row.file.substr(0, row.file.size() - 4));
    t.source = path;
    t.creator = "the GIMP authors";
    t.license = "GPL-3+ (gimp-data; /usr/share/doc/gimp-data/copyright)";
    t.width_m = t.height_m = row.size_m;
    t.nominal_size = true;
    t.kinds = row.kinds;
    t.entry = path;
    out.push_back(std::move(t));
  }
  return out;
}

Result<TextureImage> load_surface_texture_image(const SurfaceTextureInfo& info,
                                                const ZipArchive* jar, int max_side) {
  if (info.in_jar) {
    if (jar == nullptr) return failed_precondition(info.source + ": no jar to read it from");
    PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                             jar->read(info.entry, kMaxFileBytes));
    PANONAV_ASSIGN_OR_RETURN(const vision::RgbImage image,
                             codecs::decode_image(bytes, info.source));
    const std::size_t size = static_cast<std::size_t>(image.width()) * image.height() * 3;
    return downscale_texture(info.source, image.width(), image.height(), {image.data(), size},
                             max_side);
  }
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                           codecs::read_file_bytes(info.entry, kMaxFileBytes));
  PANONAV_ASSIGN_OR_RETURN(GimpPattern pattern, decode_gimp_pattern(bytes, info.source));
  return downscale_texture(info.source, pattern.image.width, pattern.image.height,
                           pattern.image.rgb, max_side);
}

}  // namespace panonav::scenegen
