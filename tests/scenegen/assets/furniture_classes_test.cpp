// SPDX-License-Identifier: Apache-2.0
// The class table on entries written here, each expectation decided by reading the entry, not
// by running the table.
#include "assets/furniture_classes.hpp"

#include <gtest/gtest.h>

#include <string>

namespace panonav::scenegen {
namespace {

struct Case {
  CatalogueItem item;
  const char* want;  // outcome_name
};

TEST(FurnitureClasses, HandPickedEntries) {
  const Case cases[] = {
      {{"Living room", "Armchair", "Seat", false, false}, "chair"},
      {{"Kitchen", "Bar stool", "Chair, Seat", false, false}, "chair"},
      {{"Living room", "Corner sofa", "Couch, Seat", false, false}, "sofa"},
      {{"Living room", "Futon couch", "", false, false}, "sofa"},
      {{"Bedroom", "Opened convertible sofa BZ", "Bed", false, false}, "clutter"},
      {{"Office", "Desk", "", false, false}, "table"},
      {{"Living room", "Coffee table", "", false, false}, "table"},
      {{"Bedroom", "Bedside table", "Nightstand", false, false}, "clutter"},
      {{"Miscellaneous", "Table tennis bat", "Sport", false, false}, "clutter"},
      {{"Living room", "Table with tablecloth", "", false, false}, "table"},
      {{"Living room", "Vertical shelves", "Shelf, Bookcase", false, false}, "bookcase"},
      {{"Kitchen", "Upper shelves cabinet", "Cupboard", false, false}, "clutter"},
      {{"Living room", "Contemporary living room", "TV, Shelves, Bookcase", false, false},
       "bookcase"},
      {{"Office", "White board", "School", false, false}, "board"},
      {{"Kitchen", "Chopping board", "", false, false}, "clutter"},
      {{"Doors and windows", "Double French window 3 panes", "", true, false}, "window"},
      {{"Doors and windows", "Double-hung window", "", true, false}, "window"},
      {{"Doors and windows", "Garage door", "", true, false}, "door"},
      {{"Doors and windows", "Screen door", "", false, false}, "door"},
      {{"Doors and windows", "Window shutter", "", false, false}, "skip"},
      {{"Doors and windows", "Elevator", "", true, false}, "skip"},
      {{"Exterior", "Porch column", "Pillar", false, false}, "column"},
      {{"Exterior", "Cafe chair", "Seat, Outdoor", false, false}, "chair"},
      {{"Exterior", "Deck chair", "Seat, Outdoor, Pool", false, false}, "skip"},
      {{"Exterior", "Palm tree", "Outdoor, Garden", false, false}, "skip"},
      {{"Characters", "Sitting female", "Human, Woman, People", false, false}, "clutter"},
      {{"Characters", "Horse", "Animal, Stable", false, false}, "skip"},
      {{"Vehicles", "Bicycle", "Bike", false, false}, "clutter"},
      {{"Vehicles", "Scooter", "Bicycle, Bike", false, false}, "clutter"},
      {{"Vehicles", "Scooter", "", false, false}, "skip"},
      {{"Vehicles", "Bus", "Car", false, false}, "skip"},
      {{"Lights", "Hanging light", "Pendant, Ceiling", false, false}, "clutter"},
      {{"Lights", "Street lamp", "Outdoor, Exterior", false, false}, "skip"},
      {{"Lights", "Outdoor lamp", "Japanese", false, false}, "skip"},
      {{"Staircases", "Spiral staircase", "", false, true}, "skip"},
      {{"Living room", "A stair", "", false, true}, "skip"},
      {{"Living room", "Oriental rug", "Carpet", false, false}, "floor"},
      {{"Miscellaneous", "Iron railing", "Balcony", false, false}, "skip"},
      {{"Bedroom", "Bed", "Double", false, false}, "clutter"},
      {{"Kitchen", "Refrigerator", "Appliance", false, false}, "clutter"},
      {{"Living room", "Yucca", "Plant", false, false}, "clutter"},
      {{"Miscellaneous", "Bill 10\xE2\x82\xAC", "Money", false, false}, "clutter"},
  };
  for (const Case& c : cases) {
    const std::optional<FurnitureClass> r = classify_furniture(c.item);
    ASSERT_TRUE(r.has_value()) << c.item.name;
    EXPECT_EQ(outcome_name(*r), c.want) << c.item.category << " / " << c.item.name;
    EXPECT_EQ(r->obstacle, std::string(c.want) != "floor") << c.item.name;
  }
}

TEST(FurnitureClasses, UnknownCategoryHasNoOutcome) {
  EXPECT_FALSE(classify_furniture({"Spaceships", "Rocket", "", false, false}).has_value());
  // A door or window with a name the table cannot read is not guessed either.
  EXPECT_FALSE(classify_furniture({"Doors and windows", "Opening", "", true, false}).has_value());
}

TEST(FurnitureClasses, WordsMatchWholeIgnoringCase) {
  EXPECT_EQ(outcome_name(*classify_furniture({"Living room", "TABLE", "", false, false})), "table");
  // "Tablecloth" is not "table"; "Armchairs" is not "armchair".
  EXPECT_EQ(outcome_name(*classify_furniture({"Living room", "Tablecloth", "", false, false})),
            "clutter");
  EXPECT_EQ(outcome_name(*classify_furniture({"Living room", "Armchairs", "", false, false})),
            "clutter");
}

TEST(FurnitureClasses, EveryRowSaysWhy) {
  for (const FurnitureClassRule& r : furniture_class_rules()) EXPECT_FALSE(r.why.empty());
}

}  // namespace
}  // namespace panonav::scenegen
