// SPDX-License-Identifier: Apache-2.0
// What part a catalogue piece can play in a furnished room (a sofa against a wall, a desk, a
// table-top object...), from its class, name, catalogue and size.
#pragma once

#include <cstdint>
#include <vector>

#include "assets/asset_library.hpp"

namespace panonav::scenegen {

enum class Role : std::uint8_t {
  kSofa,
  kChair,
  kCoffeeTable,
  kTable,  // desks and dining tables
  kBookcase,
  kBed,
  kCabinet,
  kAppliance,
  kPlant,
  kSmall,  // fits on a table top
  kFloorClutter,
  kPerson,
  kRug,  // lies on the floor and is floor (the catalogues' rugs)
};
inline constexpr int kRoles = 13;

bool plays(const FurnitureEntry& e, Role role);

// Entries of the library that can play each role, indexed by Role.
std::vector<std::vector<std::size_t>> entries_by_role(const std::vector<FurnitureEntry>& all);

}  // namespace panonav::scenegen
