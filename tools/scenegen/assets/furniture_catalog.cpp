// SPDX-License-Identifier: Apache-2.0
#include "assets/furniture_catalog.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <set>

#include "assets/furniture_classes.hpp"
#include "assets/java_properties.hpp"
#include "assets/text_numbers.hpp"

namespace panonav::scenegen {
namespace {

constexpr const char* kCatalogueEntry = "PluginFurnitureCatalog.properties";
constexpr std::uint64_t kMaxPropertiesBytes = std::uint64_t{8} << 20;

bool ends_with_ignoring_case(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char a = s[s.size() - suffix.size() + i];
    if (std::tolower(static_cast<unsigned char>(a)) != suffix[i]) return false;
  }
  return true;
}

// The numbers N of the keys "name#N", in increasing order.
std::set<int> entry_numbers(const JavaProperties& props) {
  std::set<int> numbers;
  for (const auto& [key, value] : props.values) {
    if (key.rfind("name#", 0) != 0) continue;
    const std::optional<std::int64_t> n = parse_int(std::string_view(key).substr(5));
    if (n && *n > 0 && *n < 1000000) numbers.insert(static_cast<int>(*n));
  }
  return numbers;
}

// Java's Boolean.parseBoolean: "true" in any case, everything else false.
bool java_boolean(const std::string* v) {
  if (v == nullptr || v->size() != 4) return false;
  std::string s = *v;
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s == "true";
}

}  // namespace

Result<CatalogueContents> read_furniture_catalogue(const ZipArchive& archive,
                                                   const std::string& catalog,
                                                   std::size_t archive_index) {
  PANONAV_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                           archive.read(kCatalogueEntry, kMaxPropertiesBytes));
  PANONAV_ASSIGN_OR_RETURN(const JavaProperties props,
                           parse_java_properties(bytes, archive.path() + "!" + kCatalogueEntry));
  const std::string* catalogue_license = props.find("license");

  CatalogueContents out;
  for (const int n : entry_numbers(props)) {
    std::string suffix = "#";
    suffix += std::to_string(n);
    auto get = [&](const char* key) { return props.find(key + suffix); };
    auto text = [&](const char* key) {
      const std::string* v = get(key);
      return v != nullptr ? *v : std::string();
    };
    FurnitureEntry e;
    e.catalog = catalog;
    e.archive = archive_index;
    e.id = get("id") != nullptr ? text("id") : catalog + suffix;
    e.name = text("name");
    e.category = text("category");
    e.tags = text("tags");
    e.creator = text("creator");
    e.license = get("license") != nullptr      ? text("license")
                : catalogue_license != nullptr ? *catalogue_license
                                               : std::string();
    e.door_or_window = java_boolean(get("doorOrWindow"));
    const std::string where =
        archive.path() + ": entry " + std::to_string(n) + " ('" + e.name + "')";

    // Sizes are in centimetres.
    bool sizes_ok = true;
    auto length = [&](const char* key, bool required, double fallback) {
      const std::string* v = get(key);
      if (v == nullptr) {
        if (required) sizes_ok = false;
        return fallback;
      }
      const std::optional<double> d = parse_double(trim(*v));
      if (!d) sizes_ok = false;
      return d ? *d / 100.0 : fallback;
    };
    e.width_m = length("width", true, 0.0);
    e.depth_m = length("depth", true, 0.0);
    e.height_m = length("height", true, 0.0);
    e.elevation_m = length("elevation", false, 0.0);
    e.drop_on_top_m = length("dropOnTopElevation", false, e.height_m);
    if (!sizes_ok || !(e.width_m > 0 && e.depth_m > 0 && e.height_m > 0) || e.elevation_m < 0) {
      out.problems.push_back(where + ": missing or invalid width, depth, height or elevation");
      continue;
    }
    if (const std::string* rot = get("modelRotation")) {
      const std::vector<std::string_view> words = split_words(*rot);
      std::array<double, 9> m{};
      bool ok = words.size() == 9;
      for (std::size_t i = 0; ok && i < 9; ++i) {
        const std::optional<double> d = parse_double(words[i]);
        ok = d.has_value();
        if (ok) m[i] = *d;
      }
      if (!ok) {
        out.problems.push_back(where + ": modelRotation is not 9 numbers");
        continue;
      }
      e.model_rotation = m;
    }
    std::string model = text("model");
    if (!model.empty() && model.front() == '/') model.erase(0, 1);
    if (model.empty() || !archive.contains(model)) {
      out.problems.push_back(where + ": model '" + model + "' is not in the archive");
      continue;
    }
    if (!ends_with_ignoring_case(model, ".obj")) {
      out.problems.push_back(where + ": model '" + model + "' is not an OBJ file");
      continue;
    }
    e.model_path = model;

    const CatalogueItem item{e.category, e.name, e.tags, e.door_or_window,
                             get("staircaseCutOutShape") != nullptr};
    const std::optional<FurnitureClass> c = classify_furniture(item);
    if (!c) {
      out.problems.push_back(where + ": no class rule for category '" + e.category + "'");
      continue;
    }
    e.skip = c->skip;
    e.label = c->skip ? kUnknown : c->label;
    e.obstacle = c->obstacle;
    e.class_rule = c->rule;
    out.entries.push_back(std::move(e));
  }
  return out;
}

}  // namespace panonav::scenegen
