// SPDX-License-Identifier: Apache-2.0
// The one list of free-space keys (issue 17): every key is read the same by the `--config` key
// file and by the daemon's YAML, both refuse the same out-of-range values naming the key, and
// both documents list every key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/daemon_config.hpp"
#include "nav/free_space_config.hpp"
#include "nav/free_space_keys.hpp"

namespace panonav {
namespace {

std::string key_file(const nav::FreeSpaceKey& k, const std::string& value) {
  return std::string(k.name) + " = " + value + "\n";
}

std::string yaml(const nav::FreeSpaceKey& k, const std::string& value) {
  return std::string(k.yaml_section) + ":\n  " + k.yaml_name + ": " + value + "\n";
}

std::string yaml_path(const nav::FreeSpaceKey& k) {
  return std::string(k.yaml_section) + "." + k.yaml_name;
}

// Every option the table reaches, in file units, plus the footprint's vertices.
std::vector<double> all_values(const nav::FreeSpaceOptions& o) {
  std::vector<double> v;
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    v.push_back(nav::free_space_key_value(k, o));
  }
  for (int i = 0; i < o.footprint.count; ++i) {
    v.push_back(o.footprint.xy[static_cast<std::size_t>(i)][0]);
    v.push_back(o.footprint.xy[static_cast<std::size_t>(i)][1]);
  }
  for (char c : o.self_mask_image) v.push_back(c);
  return v;
}

// Appends instead of `"'" + std::string(x) + "'"`, which GCC 12 warns about (-Wrestrict).
std::string quoted(const char* quote, const char* text) {
  std::string r(quote);
  r.append(text);
  r.append(quote);
  return r;
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

TEST(FreeSpaceKeys, NamesAreUniqueInBothReaders) {
  const auto keys = nav::free_space_keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(nav::find_free_space_key(keys[i].name), &keys[i]) << keys[i].name;
    EXPECT_EQ(nav::find_free_space_yaml_key(keys[i].yaml_section, keys[i].yaml_name), &keys[i])
        << yaml_path(keys[i]);
  }
}

TEST(FreeSpaceKeys, EveryKeyGivesTheSameOptionsInBothReaders) {
  const nav::FreeSpaceOptions defaults;
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    SCOPED_TRACE(k.name);
    std::string file_value = k.example, yaml_value = k.example;
    if (k.type == nav::KeyType::kFootprint) {
      file_value = "0.3,0.2 -0.3,0.2 -0.3,-0.2 0.3,-0.2";
      yaml_value = "[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]";
    }
    auto from_file = nav::parse_free_space_config(key_file(k, file_value), "k.conf");
    ASSERT_TRUE(from_file.is_ok()) << from_file.status().to_string();
    auto from_yaml = app::parse_daemon_config(yaml(k, yaml_value), "k.yaml");
    ASSERT_TRUE(from_yaml.is_ok()) << from_yaml.status().to_string();
    EXPECT_EQ(all_values(*from_file), all_values(from_yaml->free_space));
    // The example must change the option, or the test would not see a key that sets nothing.
    EXPECT_NE(nav::free_space_key_value(k, *from_file), nav::free_space_key_value(k, defaults));
  }
}

TEST(FreeSpaceKeys, OutOfRangeValuesAreRefusedByBothNamingTheKey) {
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    std::vector<std::string> bad;
    switch (k.type) {
      case nav::KeyType::kNumber:
      case nav::KeyType::kInteger:
      case nav::KeyType::kLabel:
        bad = {fmt(k.hi + 1), fmt(k.lo - 1)};
        if (k.lo_open) bad.push_back(fmt(k.lo));
        if (k.type != nav::KeyType::kNumber) bad.push_back(fmt(k.lo) + ".5");
        break;
      case nav::KeyType::kFootprint:
        bad = {"x"};
        break;
      case nav::KeyType::kPath:
        bad = {""};  // no file name
        break;
    }
    for (const std::string& v : bad) {
      SCOPED_TRACE(std::string(k.name) + " = " + v);
      auto from_file = nav::parse_free_space_config(key_file(k, v), "k.conf");
      ASSERT_FALSE(from_file.is_ok());
      EXPECT_NE(from_file.status().message().find(quoted("'", k.name)), std::string::npos)
          << from_file.status().message();
      auto from_yaml = app::parse_daemon_config(yaml(k, v), "k.yaml");
      ASSERT_FALSE(from_yaml.is_ok());
      EXPECT_NE(from_yaml.status().message().find(yaml_path(k)), std::string::npos)
          << from_yaml.status().message();
    }
  }
}

std::string read_doc(const char* name) {
  std::ifstream in(std::string(PANONAV_SOURCE_DIR) + "/docs/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FreeSpaceKeys, BothDocumentsListEveryKey) {
  const std::string sectors = read_doc("SECTORS.md"), config = read_doc("CONFIG.md");
  ASSERT_FALSE(sectors.empty());
  ASSERT_FALSE(config.empty());
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    EXPECT_NE(sectors.find(quoted("`", k.name)), std::string::npos)
        << "docs/SECTORS.md lacks " << k.name;
    EXPECT_NE(config.find(quoted("`", k.yaml_name)), std::string::npos)
        << "docs/CONFIG.md lacks " << yaml_path(k);
  }
}

}  // namespace
}  // namespace panonav

namespace panonav {
namespace {

TEST(FreeSpaceKeys, ShippedExampleHoldsEveryKeyAtItsDefault) {
  auto c = app::read_daemon_config(std::string(PANONAV_SOURCE_DIR) + "/config/panonav.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  const std::string text = read_doc("../config/panonav.yaml");
  const nav::FreeSpaceOptions defaults;
  for (const nav::FreeSpaceKey& k : nav::free_space_keys()) {
    EXPECT_NE(text.find(std::string(k.yaml_name) + ":"), std::string::npos) << yaml_path(k);
    // Defaults are float literals (5 degrees is 0.087266f): equal to a few ulps.
    const double want = nav::free_space_key_value(k, defaults);
    EXPECT_NEAR(nav::free_space_key_value(k, c->free_space), want, 1e-5 * (1 + std::abs(want)))
        << yaml_path(k);
  }
}

}  // namespace
}  // namespace panonav
