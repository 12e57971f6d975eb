// SPDX-License-Identifier: Apache-2.0
// The one list of FreeSpaceOptions keys, read by both the `key = value` file of
// `panonav sectors --config` (free_space_config.cpp) and the daemon's YAML `mount:` and
// `sectors:` sections (app/daemon_config.cpp). Each reader keeps its own syntax and message
// style, but names, units, limits and the write into the options come from here, so the two
// cannot drift apart again (issue 17). docs/SECTORS.md and docs/CONFIG.md list the same keys;
// free_space_keys_test checks that they do.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "nav/free_space_options.hpp"

namespace panonav::nav {

enum class KeyType : std::uint8_t {
  kNumber,     // finite decimal, in the file's unit (scale converts to the field's)
  kInteger,    // int field
  kLabel,      // class id, a uint8 field
  kFootprint,  // a vertex list; each reader has its own syntax for lists
  kPath,       // a file name (self_mask_image); each reader takes its text as it is
};

struct FreeSpaceKey {
  const char* name;          // the key-file name
  const char* yaml_section;  // "mount" or "sectors"
  const char* yaml_name;     // the name inside that YAML section
  KeyType type;
  float FreeSpaceOptions::*number = nullptr;
  int FreeSpaceOptions::*integer = nullptr;
  std::uint8_t FreeSpaceOptions::*label = nullptr;
  double scale = 1.0;  // field value = file value * scale (degrees -> radians)
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;      // (lo, hi] instead of [lo, hi]
  const char* example = "";  // an in-range, non-default value (docs and tests)
  const char* doc = "";
};

std::span<const FreeSpaceKey> free_space_keys();

// The entry for a key-file name, or for a YAML section and name; nullptr when there is none.
const FreeSpaceKey* find_free_space_key(std::string_view name);
const FreeSpaceKey* find_free_space_yaml_key(std::string_view section, std::string_view name);

// For kNumber, kInteger and kLabel: whether `value` (file unit) is within the key's limits, and
// the limits as text ("0..50", "above 0..10") for messages.
bool free_space_key_in_range(const FreeSpaceKey& key, double value);
std::string free_space_key_range(const FreeSpaceKey& key);

// Writes an in-range `value` (file unit) into the key's field; the caller checked the range.
void set_free_space_key(const FreeSpaceKey& key, double value, FreeSpaceOptions& options);
// The key's field in file units (defaults: pass FreeSpaceOptions{}).
double free_space_key_value(const FreeSpaceKey& key, const FreeSpaceOptions& options);

}  // namespace panonav::nav
