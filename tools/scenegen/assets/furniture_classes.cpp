// SPDX-License-Identifier: Apache-2.0
#include "assets/furniture_classes.hpp"

#include <array>
#include <string>
#include <vector>

namespace panonav::scenegen {
namespace {

// The categories whose entries are meant for inside a home.
constexpr std::string_view kIndoor = "Bathroom|Bedroom|Kitchen|Living room|Office|Miscellaneous";
constexpr std::string_view kDoorsAndWindows = "Doors and windows";

constexpr FurnitureClassRule keep(std::string_view categories, std::string_view names,
                                  std::string_view tags, Label label, std::string_view why,
                                  Requirement req = Requirement::kNone) {
  return {categories, names, tags, req, false, label, true, why};
}
constexpr FurnitureClassRule skip(std::string_view categories, std::string_view names,
                                  std::string_view tags, std::string_view why,
                                  Requirement req = Requirement::kNone) {
  return {categories, names, tags, req, true, kClutter, true, why};
}

constexpr FurnitureClassRule drive_over(std::string_view categories, std::string_view names,
                                        Label label, std::string_view why) {
  return {categories, names, "", Requirement::kNone, false, label, false, why};
}

// Reviewed against every entry of the five installed catalogues (820 entries); the test
// tests/scenegen/assets/installed_assets_test.cpp prints the counts per outcome and row.
constexpr std::array kRules = {
    // Stairs lead to a floor the scene does not have.
    skip("", "", "", "a staircase needs a second storey", Requirement::kStaircase),
    skip("Staircases", "", "", "a staircase needs a second storey"),

    // Doors and windows: set into a wall by the generator.
    skip(kDoorsAndWindows, "shutter", "", "hangs outside the window"),
    keep(kDoorsAndWindows, "window", "", kWindow, "French windows are windows too"),
    keep(kDoorsAndWindows, "door", "", kDoor, "including glass, garage and elevator doors"),
    skip(kDoorsAndWindows, "elevator", "", "a whole cabin behind the wall, not a door"),
    keep("", "window", "", kWindow, "a window filed elsewhere", Requirement::kDoorOrWindow),
    keep("", "door", "", kDoor, "a door filed elsewhere", Requirement::kDoorOrWindow),

    // People and animals are the clutter a home has.
    skip("Characters", "horse", "", "a farm animal, not a room's"),
    keep("Characters", "", "", kClutter, "people (Reallusion, Kator Legaz) and pets"),

    keep("Vehicles", "bike|bicycle|tricycle|stroller|skateboard", "", kClutter,
         "kept in a hall or a child's room"),
    keep("Vehicles", "", "bike|bicycle", kClutter, "a kick scooter"),
    skip("Vehicles", "", "", "cars, buses, trucks, motorbikes, a fork lift"),

    skip("Lights", "", "outdoor|exterior", "street and garden lights"),
    skip("Lights", "street|lamppost|outdoor|park|porch", "", "street and garden lights"),
    keep("Lights", "", "", kClutter, "floor, desk, wall and ceiling lamps"),

    // Outdoor furniture that would look at home indoors is kept; the garden is not.
    keep("Exterior", "column", "", kColumn, "porch columns: pillars in a room"),
    skip("Exterior", "deck chair|beach chair|relax chair|pool lounge", "", "pool-side loungers"),
    keep("Exterior", "chair|armchair", "", kChair, "cafe, folding, teak and rattan chairs"),
    keep("Exterior", "sofa", "", kSofa, "a rattan sofa"),
    keep("Exterior", "table", "", kTable, "cafe, garden and rattan tables"),
    skip("Exterior", "", "", "gardens, streets, pools, trees, benches, sheds"),

    // Indoor categories: the name says the class.
    drive_over(kIndoor, "rug|carpet|bathmat|doormat|tatami", kFloor,
               "a few millimetres high: floor the robot drives over"),
    skip(kIndoor, "fence|railing|shipping container|chimney|mower", "",
         "outdoor things filed under Miscellaneous"),
    keep(kIndoor, "white board|whiteboard|blackboard", "", kBoard, "the board class itself"),
    keep(kIndoor, "bedside table|changing table|table fan|football table|table tennis bat", "",
         kClutter, "named 'table' but not one: cabinets, a fan, a game, a bat"),
    keep(kIndoor, "table|desk|workbench", "", kTable, "tables, desks, workbenches"),
    keep(kIndoor, "opened convertible sofa", "", kClutter, "unfolded, it is a bed"),
    keep(kIndoor, "sofa|couch", "", kSofa, "seats for two or more"),
    keep(kIndoor, "abdominal bench", "", kClutter, "fitness equipment"),
    keep(kIndoor, "chair|armchair|stool|bench|seat|puff|wheelchair", "", kChair,
         "seats for one, stools and benches"),
    keep(kIndoor, "cabinet|cupboard", "", kClutter, "cabinets are clutter, even with shelves"),
    keep(kIndoor, "bookcase|bookshelf|shelves|shelf", "", kBookcase, "open shelving"),
    keep(kIndoor, "", "bookcase", kBookcase, "a living-room wall unit of shelves"),
    keep(kIndoor, "", "", kClutter,
         "beds, wardrobes, appliances, plants, radiators, decoration, small objects"),
};

char lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

// Lower-case words: runs of ASCII letters and digits and of non-ASCII bytes (UTF-8 letters).
std::vector<std::string> words_of(std::string_view s) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    const bool part =
        (u >= '0' && u <= '9') || (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u >= 0x80;
    if (part) {
      word += lower(c);
    } else if (!word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

// Calls fn(alternative) for each '|'-separated alternative; true if any call is true.
template <typename Fn>
bool any_alternative(std::string_view list, Fn&& fn) {
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find('|', start);
    if (end == std::string_view::npos) end = list.size();
    if (fn(list.substr(start, end - start))) return true;
    start = end + 1;
  }
  return false;
}

bool contains_phrase(const std::vector<std::string>& words, std::string_view phrase) {
  const std::vector<std::string> p = words_of(phrase);
  if (p.empty() || p.size() > words.size()) return false;
  for (std::size_t i = 0; i + p.size() <= words.size(); ++i) {
    bool all = true;
    for (std::size_t j = 0; j < p.size() && all; ++j) all = words[i + j] == p[j];
    if (all) return true;
  }
  return false;
}

bool matches(const FurnitureClassRule& rule, const CatalogueItem& item,
             const std::vector<std::string>& name_words,
             const std::vector<std::string>& tag_words) {
  if (rule.requirement == Requirement::kDoorOrWindow && !item.door_or_window) return false;
  if (rule.requirement == Requirement::kStaircase && !item.staircase) return false;
  if (!rule.categories.empty() &&
      !any_alternative(rule.categories, [&](std::string_view c) { return c == item.category; })) {
    return false;
  }
  if (!rule.name_words.empty() && !any_alternative(rule.name_words, [&](std::string_view p) {
        return contains_phrase(name_words, p);
      })) {
    return false;
  }
  if (!rule.tag_words.empty() && !any_alternative(rule.tag_words, [&](std::string_view p) {
        return contains_phrase(tag_words, p);
      })) {
    return false;
  }
  return true;
}

}  // namespace

std::span<const FurnitureClassRule> furniture_class_rules() {
  return kRules;
}

std::optional<FurnitureClass> classify_furniture(const CatalogueItem& item) {
  const std::vector<std::string> name_words = words_of(item.name);
  const std::vector<std::string> tag_words = words_of(item.tags);
  for (std::size_t i = 0; i < kRules.size(); ++i) {
    const FurnitureClassRule& r = kRules[i];
    if (matches(r, item, name_words, tag_words)) {
      return FurnitureClass{r.skip, r.label, r.obstacle, static_cast<int>(i)};
    }
  }
  return std::nullopt;
}

std::string_view outcome_name(const FurnitureClass& c) {
  static constexpr std::string_view kNames[] = {
      "unknown", "beam", "board", "bookcase", "ceiling", "chair", "clutter",
      "column",  "door", "floor", "sofa",     "table",   "wall",  "window"};
  if (c.skip) return "skip";
  return c.label <= kWindow ? kNames[c.label] : "unknown";
}

}  // namespace panonav::scenegen
