// SPDX-License-Identifier: Apache-2.0
// firmware_if/panonav.dbc and docs/PROTOCOL.md agree with panonav_can.h: the DBC's layout
// decodes frames made by the C encoder to the values that went in, and the worked example
// in the docs is byte for byte what the encoder sends.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>

#include "scan_fixture.hpp"

namespace {

struct Signal {
  int start = 0;
  int length = 0;
  double factor = 1;
  double max = 0;
  bool little_endian = true;
  bool is_signed = false;
};

struct Message {
  uint32_t id = 0;
  int dlc = 0;
  std::map<std::string, Signal> signals;
  std::map<std::string, std::map<int, std::string>> values;
};

// Just the subset of DBC that the file uses: BO_, SG_ (no multiplexing), VAL_, BA_.
std::map<std::string, Message> parse_dbc(const std::string& path, std::map<uint32_t, int>* fmt) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::map<std::string, Message> out;
  std::map<uint32_t, std::string> by_id;
  // sscanf rather than std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.
  std::string line;
  std::string current;
  while (std::getline(in, line)) {
    char name[64];
    unsigned id = 0;
    int a = 0, b = 0, n = 0;
    char endian = 0, sign = 0;
    double factor = 0, offset = 0, lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "BO_ %u %63[^:]: %d", &id, name, &a) == 3) {
      current = name;
      out[current].id = id;
      out[current].dlc = a;
      by_id[id] = current;
    } else if (std::sscanf(line.c_str(), " SG_ %63s : %d|%d@%c%c (%lf,%lf) [%lf|%lf]", name, &a, &b,
                           &endian, &sign, &factor, &offset, &lo, &hi) == 9) {
      Signal sg;
      sg.start = a;
      sg.length = b;
      sg.little_endian = endian == '1';
      sg.is_signed = sign == '-';
      sg.factor = factor;
      sg.max = hi;
      out[current].signals[name] = sg;
    } else if (std::sscanf(line.c_str(), "VAL_ %u %63s %n", &id, name, &n) == 2 && n > 0) {
      std::istringstream vs(line.substr(static_cast<size_t>(n)));
      int v;
      std::string label;
      auto& table = out[by_id[id]].values[name];
      while (vs >> v >> std::quoted(label)) table[v] = label;
    } else if (std::sscanf(line.c_str(), "BA_ \"VFrameFormat\" BO_ %u %d;", &id, &a) == 2) {
      (*fmt)[id] = a;
    }
  }
  return out;
}

// Intel (little-endian) unsigned signal: bit `start` is bit start%8 of byte start/8.
uint64_t extract(const panonav_can_frame& f, const Signal& s) {
  uint64_t v = 0;
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    v |= static_cast<uint64_t>((f.data[bit / 8] >> (bit % 8)) & 1u) << i;
  }
  return v;
}

class Dbc : public ::testing::Test {
 protected:
  void SetUp() override {
    msgs = parse_dbc(std::string(PANONAV_FIRMWARE_IF_DIR) + "/panonav.dbc", &formats);
    panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  }
  const Signal& sig(const std::string& msg, const std::string& name) {
    static const Signal kNone{};
    auto it = msgs.find(msg);
    if (it == msgs.end() || !it->second.signals.count(name)) {
      ADD_FAILURE() << msg << "." << name << " missing from the DBC";
      return kNone;
    }
    return it->second.signals.at(name);
  }
  std::map<std::string, Message> msgs;
  std::map<uint32_t, int> formats;
  panonav_can_tx tx;
};

TEST_F(Dbc, MessagesIdsAndLengths) {
  ASSERT_EQ(msgs.size(), PANONAV_CAN_MSG_COUNT);
  const uint32_t b = PANONAV_CAN_DEFAULT_BASE_ID;
  EXPECT_EQ(msgs["PanonavStatus"].id, b + PANONAV_CAN_MSG_STATUS);
  EXPECT_EQ(msgs["PanonavScanHeader"].id, b + PANONAV_CAN_MSG_SCAN_HEADER);
  EXPECT_EQ(msgs["PanonavScanData"].id, b + PANONAV_CAN_MSG_SCAN_DATA);
  EXPECT_EQ(msgs["PanonavScanDataFd"].id, b + PANONAV_CAN_MSG_SCAN_DATA_FD);
  EXPECT_EQ(msgs["PanonavStatus"].dlc, static_cast<int>(PANONAV_CAN_CLASSIC_LEN));
  EXPECT_EQ(msgs["PanonavScanHeader"].dlc, static_cast<int>(PANONAV_CAN_CLASSIC_LEN));
  EXPECT_EQ(msgs["PanonavScanData"].dlc, static_cast<int>(PANONAV_CAN_CLASSIC_LEN));
  EXPECT_EQ(msgs["PanonavScanDataFd"].dlc, static_cast<int>(PANONAV_CAN_FD_LEN));
  EXPECT_EQ(formats[b + PANONAV_CAN_MSG_SCAN_DATA_FD], 14) << "StandardCAN_FD";
}

TEST_F(Dbc, EveryMessageHasCrcAndCounterAndEveryBitIsDescribedOnce) {
  for (const auto& [name, m] : msgs) {
    EXPECT_EQ(sig(name, "Crc").start, 0) << name;
    EXPECT_EQ(sig(name, "Crc").length, 8) << name;
    EXPECT_EQ(sig(name, "Counter").start, 8) << name;
    EXPECT_EQ((1u << sig(name, "Counter").length) - 1, PANONAV_CAN_COUNTER_MASK) << name;
    std::vector<int> used(static_cast<size_t>(m.dlc) * 8, 0);
    for (const auto& [sname, s] : m.signals) {
      EXPECT_TRUE(s.little_endian && !s.is_signed) << name << "." << sname;
      for (int i = 0; i < s.length; ++i) {
        ASSERT_LT(s.start + i, m.dlc * 8) << name << "." << sname;
        ++used[static_cast<size_t>(s.start + i)];
      }
    }
    for (size_t bit = 0; bit < used.size(); ++bit)
      EXPECT_LE(used[bit], 1) << name << " bit " << bit;
  }
}

TEST_F(Dbc, SectorSignalsMatchTheHeader) {
  for (const auto& [name, per] :
       {std::pair{std::string("PanonavScanData"), PANONAV_CAN_SECTORS_CLASSIC},
        std::pair{std::string("PanonavScanDataFd"), PANONAV_CAN_SECTORS_FD}}) {
    size_t sectors = 0;
    for (const auto& [sname, s] : msgs[name].signals) sectors += sname.rfind("Sector", 0) == 0;
    EXPECT_EQ(sectors, 2 * per) << name;
    for (unsigned k = 0; k < per; ++k) {
      const auto& r = sig(name, "Sector" + std::to_string(k) + "Range");
      const auto& st = sig(name, "Sector" + std::to_string(k) + "State");
      EXPECT_EQ(r.start,
                static_cast<int>(8 * (PANONAV_CAN_DATA_PREFIX + k * PANONAV_CAN_SECTOR_BYTES)));
      EXPECT_EQ(r.length, static_cast<int>(PANONAV_CAN_RANGE_BITS));
      EXPECT_DOUBLE_EQ(r.factor, 0.01);
      EXPECT_NEAR(r.max, PANONAV_CAN_RANGE_MAX_CM / 100.0, 1e-9);
      EXPECT_EQ(st.start, r.start + r.length);
      EXPECT_EQ(st.length, 2);
      const auto& names = msgs[name].values["Sector" + std::to_string(k) + "State"];
      EXPECT_EQ(names.at(PANONAV_CAN_STATE_UNKNOWN), "Unknown");
      EXPECT_EQ(names.at(PANONAV_CAN_STATE_FREE), "Free");
      EXPECT_EQ(names.at(PANONAV_CAN_STATE_OBSTACLE), "Obstacle");
    }
  }
  EXPECT_EQ(sig("PanonavScanHeader", "SectorCount").max, PANONAV_CAN_MAX_SECTORS);
  EXPECT_EQ((1ull << sig("PanonavScanHeader", "TimestampMs").length) - 1,
            PANONAV_CAN_TIMESTAMP_MASK);
}

TEST_F(Dbc, DecodesEncodedScansToTheirValues) {
  for (bool fd : {false, true}) {
    auto scan = panonav_test::make_scan(65, fd, 42, 0xABCDEF);
    scan.header.flags |= PANONAV_CAN_SCAN_FLAG_STOP;
    const auto frames = panonav_test::encode(tx, scan);
    ASSERT_FALSE(frames.empty());
    const std::string hn = "PanonavScanHeader";
    EXPECT_EQ(extract(frames[0], sig(hn, "Sequence")), 42u);
    EXPECT_EQ(extract(frames[0], sig(hn, "SectorCount")), 65u);
    EXPECT_EQ(extract(frames[0], sig(hn, "TimestampMs")), 0xABCDEFu);
    EXPECT_EQ(extract(frames[0], sig(hn, "FlagFd")), fd ? 1u : 0u);
    EXPECT_EQ(extract(frames[0], sig(hn, "FlagStop")), 1u);
    EXPECT_EQ(extract(frames[0], sig(hn, "Crc")), frames[0].data[0]);
    const std::string dn = fd ? "PanonavScanDataFd" : "PanonavScanData";
    const unsigned per = fd ? PANONAV_CAN_SECTORS_FD : PANONAV_CAN_SECTORS_CLASSIC;
    uint64_t counter = extract(frames[1], sig(dn, "Counter"));
    for (size_t f = 1; f < frames.size(); ++f) {
      EXPECT_EQ(frames[f].id, msgs[dn].id);
      EXPECT_EQ(extract(frames[f], sig(dn, "FrameIndex")), f - 1);
      EXPECT_EQ(extract(frames[f], sig(dn, "Sequence")), 42u);
      EXPECT_EQ(extract(frames[f], sig(dn, "Counter")), (counter + f - 1) & 0x0F);
      for (unsigned k = 0; k < per; ++k) {
        const size_t i = (f - 1) * per + k;
        if (i >= 65) break;
        const auto& r = sig(dn, "Sector" + std::to_string(k) + "Range");
        EXPECT_NEAR(extract(frames[f], r) * r.factor, scan.sectors[i].range_cm / 100.0, 1e-9);
        EXPECT_EQ(extract(frames[f], sig(dn, "Sector" + std::to_string(k) + "State")),
                  scan.sectors[i].state);
      }
    }
  }
}

TEST_F(Dbc, HealthBitsMatchTheHeader) {
  const std::pair<const char*, uint8_t> bits[] = {
      {"HealthCamera", PANONAV_CAN_HEALTH_CAMERA},
      {"HealthInference", PANONAV_CAN_HEALTH_INFERENCE},
      {"HealthLatency", PANONAV_CAN_HEALTH_LATENCY},
      {"HealthDegradedModel", PANONAV_CAN_HEALTH_DEGRADED_MODEL},
      {"HealthBus", PANONAV_CAN_HEALTH_BUS}};
  for (const auto& [name, bit] : bits) {
    panonav_can_status s{0, bit, 1234, 7};
    panonav_can_frame f;
    ASSERT_EQ(panonav_can_encode_status(&tx, &s, &f), 0);
    for (const auto& [other, obit] : bits) {
      EXPECT_EQ(extract(f, sig("PanonavStatus", other)), obit == bit ? 1u : 0u) << name << other;
    }
    EXPECT_EQ(extract(f, sig("PanonavStatus", "ProtocolVersion")), PANONAV_CAN_PROTOCOL_VERSION);
    EXPECT_EQ(extract(f, sig("PanonavStatus", "LatencyMs")), 1234u);
    EXPECT_EQ(extract(f, sig("PanonavStatus", "LastSequence")), 7u);
  }
}

}  // namespace

namespace {

// The candump lines of the worked example in docs/PROTOCOL.md are what the encoder sends.
TEST(ProtocolDoc, WorkedExampleIsWhatTheEncoderSends) {
  std::ifstream in(std::string(PANONAV_SOURCE_DIR) + "/docs/PROTOCOL.md");
  ASSERT_TRUE(in);
  std::vector<std::string> doc;
  std::string line;
  const std::string marker = ") can0 ";
  while (std::getline(in, line)) {
    const size_t p = line.find(marker);
    if (line.rfind("(", 0) == 0 && p != std::string::npos)
      doc.push_back(line.substr(p + marker.size()));
  }
  panonav_can_tx tx;
  panonav_can_tx_init(&tx, PANONAV_CAN_DEFAULT_BASE_ID);
  panonav_can_scan s{};
  s.header = {7, 0, 4, 123456};
  s.sectors[0] = {125, PANONAV_CAN_STATE_FREE};
  s.sectors[1] = {80, PANONAV_CAN_STATE_OBSTACLE};
  s.sectors[2] = {0, PANONAV_CAN_STATE_UNKNOWN};
  s.sectors[3] = {300, PANONAV_CAN_STATE_FREE};
  auto frames = panonav_test::encode(tx, s);
  panonav_can_status st{1, PANONAV_CAN_HEALTH_DEGRADED_MODEL, 42, 7};
  panonav_can_frame f;
  ASSERT_EQ(panonav_can_encode_status(&tx, &st, &f), 0);
  frames.push_back(f);
  std::vector<std::string> sent;
  for (const auto& fr : frames) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "%03X#", static_cast<unsigned>(fr.id));
    std::string text = buf;
    for (int i = 0; i < fr.len; ++i) {
      std::snprintf(buf, sizeof(buf), "%02X", fr.data[i]);
      text += buf;
    }
    sent.push_back(text);
  }
  EXPECT_EQ(doc, sent);
}

}  // namespace
