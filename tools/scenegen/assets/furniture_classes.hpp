// SPDX-License-Identifier: Apache-2.0
// The one reviewed table that turns a Sweet Home 3D catalogue entry into what a synthetic room
// does with it: one of the FreDSNet classes of scene.hpp (a board, a chair, clutter, ...) or
// "skip" for what has no place in an indoor scene (stairs, cars, trees, outdoor furniture).
// Rows are tried in order and the first that matches decides, so every entry gets exactly one
// outcome; an entry no row matches (a category this table has never seen) gets none, which the
// asset library reports and the tests check never happens on the installed catalogues. The
// rules, and why, are in docs/ASSETS.md.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "scene.hpp"

namespace panonav::scenegen {

// What the catalogue says about an entry, as the rules see it.
struct CatalogueItem {
  std::string_view category;
  std::string_view name;
  std::string_view tags;  // comma-separated
  bool door_or_window = false;
  bool staircase = false;  // has a staircaseCutOutShape
};

enum class Requirement : std::uint8_t { kNone, kDoorOrWindow, kStaircase };

struct FurnitureClassRule {
  // Each field is a '|'-separated list of alternatives; "" matches anything. Categories match
  // whole; names and tags match as whole words, ignoring ASCII case ("table" matches
  // "Coffee table", not "Tablecloth"; "deck chair" needs both words in that order).
  std::string_view categories;
  std::string_view name_words;
  std::string_view tag_words;
  Requirement requirement = Requirement::kNone;
  bool skip = false;
  Label label = kClutter;
  bool obstacle = true;  // false: the robot drives over it (rugs)
  std::string_view why;
};

struct FurnitureClass {
  bool skip = false;
  Label label = kClutter;
  bool obstacle = true;
  int rule = -1;  // the deciding row of furniture_class_rules()
};

std::span<const FurnitureClassRule> furniture_class_rules();

// The first matching row's outcome; nullopt when no row matches.
std::optional<FurnitureClass> classify_furniture(const CatalogueItem& item);

// "chair", "clutter", ... (docs/FREDSNET.md's names), or "skip".
std::string_view outcome_name(const FurnitureClass& c);

}  // namespace panonav::scenegen
