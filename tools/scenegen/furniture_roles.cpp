// SPDX-License-Identifier: Apache-2.0
#include "furniture_roles.hpp"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <string>

namespace panonav::scenegen {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_any(const std::string& text, std::initializer_list<const char*> words) {
  return std::any_of(words.begin(), words.end(),
                     [&](const char* w) { return text.find(w) != std::string::npos; });
}

}  // namespace

bool plays(const FurnitureEntry& e, Role role) {
  if (e.door_or_window) return false;
  const std::string name = lower(e.name), category = lower(e.category), catalog = lower(e.catalog);
  const double h = e.height_m, w = e.width_m, d = e.depth_m;
  const bool person = catalog.find("reallusion") != std::string::npos;
  if (person) return role == Role::kPerson && h > 1.0;
  if (role == Role::kRug) return e.label == kFloor && !e.obstacle;
  switch (role) {
    case Role::kSofa:
      return e.label == kSofa;
    case Role::kChair:
      return e.label == kChair && h > 0.5 && h < 1.4;
    case Role::kCoffeeTable:
      return e.label == kTable && h >= 0.25 && h <= 0.55;
    case Role::kTable:
      return e.label == kTable && h >= 0.6 && h <= 1.0 && std::max(w, d) >= 0.6;
    case Role::kBookcase:
      return e.label == kBookcase;
    case Role::kBed:
      return e.label == kClutter && has_any(name, {"bed"}) &&
             !has_any(name, {"bedside", "table"}) && std::min(w, d) > 0.8 && h < 1.5;
    case Role::kCabinet:
      return e.label == kClutter && h > 0.4 &&
             has_any(name, {"cabinet", "wardrobe", "dresser", "chest", "sideboard", "cupboard",
                            "drawer", "shelf", "buffet", "closet", "commode", "locker"});
    case Role::kAppliance:
      return e.label == kClutter && h > 0.5 && category.find("kitchen") != std::string::npos;
    case Role::kPlant:
      return e.label == kClutter && h > 0.2 && has_any(name, {"plant", "tree", "flower", "cactus"});
    case Role::kSmall:
      return e.label == kClutter && h > 0.03 && h < 0.5 && w < 0.6 && d < 0.6;
    case Role::kFloorClutter:
      return e.label == kClutter && h >= 0.15 && h <= 1.6 && w * d < 1.2 && w * d > 0.01;
    case Role::kPerson:
    case Role::kRug:
      return false;
  }
  return false;
}

std::vector<std::vector<std::size_t>> entries_by_role(const std::vector<FurnitureEntry>& all) {
  std::vector<std::vector<std::size_t>> out(kRoles);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (int r = 0; r < kRoles; ++r) {
      if (plays(all[i], static_cast<Role>(r))) out[static_cast<std::size_t>(r)].push_back(i);
    }
  }
  return out;
}

}  // namespace panonav::scenegen
