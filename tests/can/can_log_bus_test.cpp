// SPDX-License-Identifier: Apache-2.0
// The candump -L log backend: exact lines, a write/read round trip, and can-utils' own
// log2asc reading what we wrote.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "can/can_log_bus.hpp"
#include "can/mock_can_bus.hpp"
#include "panonav/can_scan_sender.hpp"

namespace {

using panonav::CanFrame;
using panonav::CanLogBus;

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("panonav_can_" + std::to_string(::getpid()) + "_" + name);
}

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.fd = fd;
  for (auto b : bytes) f.data[f.len++] = b;
  return f;
}

TEST(CandumpLine, ClassicAndFdFormats) {
  char buf[200];
  const auto f = frame(0x301, {0x7F, 0x00, 0x07, 0x04, 0x00, 0x40, 0xE2, 0x01});
  ASSERT_GT(panonav::format_candump_line(f, 1700000000123456ull, "can0", buf, sizeof(buf)), 0u);
  EXPECT_STREQ(buf, "(1700000000.123456) can0 301#7F0007040040E201\n");
  CanFrame fd;
  fd.id = 0x303;
  fd.fd = true;
  fd.len = 64;
  for (int i = 0; i < 64; ++i) fd.data[static_cast<size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_GT(panonav::format_candump_line(fd, 5, "vcan0", buf, sizeof(buf)), 0u);
  std::string expect = "(0.000005) vcan0 303##0";
  for (int i = 0; i < 64; ++i) {
    char h[3];
    std::snprintf(h, sizeof(h), "%02X", i);
    expect += h;
  }
  EXPECT_EQ(std::string(buf), expect + "\n");
  EXPECT_EQ(panonav::format_candump_line(fd, 5, "vcan0", buf, 20), 0u) << "too small";
}

TEST(CandumpLine, ParseAcceptsWhatCanUtilsWritesAndRejectsJunk) {
  auto r = panonav::parse_candump_line("(1.000001) can0 12345678#DEADBEEF T\n");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->id, 0x12345678u);
  EXPECT_EQ(r->len, 4);
  EXPECT_EQ(r->data[0], 0xDE);
  r = panonav::parse_candump_line("(1.0) can1 303##1" + std::string(24, 'a'));
  ASSERT_TRUE(r.is_ok());
  EXPECT_TRUE(r->fd);
  EXPECT_EQ(r->len, 12);
  for (const char* bad : {"", "can0 301#00", "(1.0) can0 301", "(1.0) can0 301#0",
                          "(1.0) can0 301#GG", "(1.0) can0 301#000102030405060708",
                          "(1.0) can0 301##1"
                          "0011223344556677889900",
                          "(1.0) can0 301#R", "(1.0) can0 123456789#00"}) {
    const auto p = panonav::parse_candump_line(bad);
    EXPECT_EQ(p.status().code(), panonav::StatusCode::kDataLoss) << bad;
  }
}

TEST(CanLogBus, WriteThenReadBack) {
  const auto path = temp_path("rt.log");
  std::filesystem::remove(path);
  std::uint64_t t = 1000;
  {
    auto w = CanLogBus::create_writer(path.string(), "can0", [&] { return t += 250; });
    ASSERT_TRUE(w.is_ok()) << w.status().to_string();
    panonav::CanScanSender sender(*w, {PANONAV_CAN_DEFAULT_BASE_ID, true});
    panonav::SectorScan s;
    s.count = 40;
    for (int i = 0; i < 40; ++i)
      s.sectors[static_cast<size_t>(i)] = {0.5f * i, panonav::SectorState::kFree};
    ASSERT_TRUE(sender.send(s).is_ok());
    ASSERT_TRUE(sender.send_status(PANONAV_CAN_HEALTH_CAMERA, 3).is_ok());
    EXPECT_EQ(w->counters().frames_sent, 4u);
  }
  auto r = CanLogBus::open_reader(path.string());
  ASSERT_TRUE(r.is_ok());
  std::vector<CanFrame> frames;
  while (true) {
    auto f = r->receive(std::chrono::milliseconds(0));
    if (!f.is_ok()) {
      EXPECT_EQ(f.status().code(), panonav::StatusCode::kEndOfStream);
      break;
    }
    frames.push_back(*f);
  }
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[1].len, 64);
  EXPECT_TRUE(frames[1].fd);
  EXPECT_EQ(frames[3].id, PANONAV_CAN_DEFAULT_BASE_ID + PANONAV_CAN_MSG_STATUS);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("(0.001250) can0 301#", 0), 0u) << first;
  std::filesystem::remove(path);
}

TEST(CanLogBus, AMissingFolderIsMadeAndOneThatCannotBeIsNamed) {
  const auto root = temp_path("folders");
  std::filesystem::remove_all(root);
  const std::string nested = (root / "out" / "run" / "can.log").string();
  auto w = CanLogBus::create_writer(nested, "can0");
  ASSERT_TRUE(w.is_ok()) << w.status().to_string();
  EXPECT_TRUE(w->send(frame(0x301, {1, 2})).is_ok());
  EXPECT_TRUE(std::filesystem::is_regular_file(nested));
  // A regular file where the folder should be: nothing can make it.
  { std::ofstream(root / "plain") << "x"; }
  const std::string blocked = (root / "plain" / "x.log").string();
  auto b = CanLogBus::create_writer(blocked, "can0");
  EXPECT_EQ(b.status().code(), panonav::StatusCode::kIoError);
  EXPECT_NE(b.status().message().find(blocked), std::string::npos) << b.status().message();
  std::filesystem::remove_all(root);
}

TEST(CanLogBus, ErrorsNameTheFile) {
  EXPECT_EQ(CanLogBus::create_writer("/tmp/x.log", "has space").status().code(),
            panonav::StatusCode::kInvalidArgument);
  const auto path = temp_path("bad.log");
  { std::ofstream(path) << "(1.0) can0 301#00\n(1.0) can0 zz#00\n"; }
  auto r = CanLogBus::open_reader(path.string());
  ASSERT_TRUE(r.is_ok());
  EXPECT_TRUE(r->receive({}).is_ok());
  const auto e = r->receive({});
  EXPECT_EQ(e.status().code(), panonav::StatusCode::kDataLoss);
  EXPECT_NE(e.status().message().find(":2:"), std::string::npos) << e.status().message();
  std::filesystem::remove(path);
}

// can-utils' log2asc parses the candump -L format; it must accept every line we write.
TEST(CanLogBus, Log2ascReadsOurLog) {
  if (std::system("command -v log2asc >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "log2asc (can-utils) is not installed: install can-utils to run this test";
  }
  const auto path = temp_path("asc.log");
  const auto asc = temp_path("out.asc");
  std::filesystem::remove(path);
  {
    std::uint64_t t = 1700000000000000ull;
    auto w = CanLogBus::create_writer(path.string(), "can0", [&] { return t += 1000; });
    ASSERT_TRUE(w.is_ok());
    panonav::CanScanSender classic(*w, {});
    panonav::SectorScan s;
    s.count = 6;
    ASSERT_TRUE(classic.send(s).is_ok());
    panonav::CanScanSender fd(*w, {0x400, true});
    ASSERT_TRUE(fd.send(s).is_ok());
  }
  const std::string cmd = "log2asc -I " + path.string() + " -O " + asc.string() + " can0";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(asc);
  std::stringstream text;
  text << in.rdbuf();
  const std::string out = text.str();
  EXPECT_NE(out.find("301"), std::string::npos) << out;
  EXPECT_NE(out.find("302"), std::string::npos) << out;
  EXPECT_NE(out.find("CANFD"), std::string::npos) << "the FD frame is written as CAN FD\n" << out;
  std::filesystem::remove(path);
  std::filesystem::remove(asc);
}

}  // namespace
