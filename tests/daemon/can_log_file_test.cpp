// SPDX-License-Identifier: Apache-2.0
// The daemon's candump log as a file (platform/can/can_log_bus): every frame is in the file
// as soon as send() returns (a process that dies loses nothing it sent; before, about 100 lines
// waited in a stdio buffer), only whole lines ever (a failed write does not tear the next
// frame's line), and never written through a symlink.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "can/can_log_bus.hpp"
#include "panonav/status.hpp"

namespace panonav {
namespace {

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("panonav_can_log_file_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

CanFrame frame(std::uint8_t k) {
  CanFrame f;
  f.id = 0x301;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(k + i);
  return f;
}

TEST(CanLogFile, EachFrameIsInTheFileWhenSendReturns) {
  const std::string log = temp_dir("each") + "/can.log";
  auto w = CanLogBus::create_writer(log, "can0", [] { return 1'000'000ull; });
  ASSERT_TRUE(w.is_ok()) << w.status().to_string();
  for (std::uint8_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(w->send(frame(k)).is_ok());
    const std::vector<std::string> lines = lines_of(log);
    ASSERT_EQ(lines.size(), k + 1u) << "frame " << int(k) << " not in the file yet";
    auto back = parse_candump_line(lines.back());
    ASSERT_TRUE(back.is_ok()) << back.status().to_string();
    EXPECT_EQ(back->data[0], k);
  }
}

// The process dies without destructors or exit handlers (_exit, as after a fatal signal).
TEST(CanLogFile, NothingIsLostWhenTheProcessDies) {
  const std::string log = temp_dir("dies") + "/can.log";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto w = CanLogBus::create_writer(log, "can0");
    if (!w.is_ok()) _exit(2);
    for (int k = 0; k < 100; ++k) {
      if (!w->send(frame(static_cast<std::uint8_t>(k))).is_ok()) _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const std::vector<std::string> lines = lines_of(log);
  ASSERT_EQ(lines.size(), 100u);
  for (const std::string& l : lines) EXPECT_TRUE(parse_candump_line(l).is_ok()) << l;
}

// A write cut short (file size limit, full disk) leaves part of a line; the next frame must
// still be a line of its own. RLIMIT_FSIZE cuts the second line after 20 bytes; with the limit
// lifted again the third frame goes out.
TEST(CanLogFile, AShortWriteDoesNotTearTheNextLine) {
  const std::string log = temp_dir("short") + "/can.log";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    auto w = CanLogBus::create_writer(log, "can0", [] { return 1'000'000ull; });
    if (!w.is_ok()) _exit(2);
    if (!w->send(frame(1)).is_ok()) _exit(3);
    const auto first = static_cast<rlim_t>(std::filesystem::file_size(log));
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit small = old;
    small.rlim_cur = first + 20;
    if (setrlimit(RLIMIT_FSIZE, &small) != 0) _exit(4);
    if (w->send(frame(2)).is_ok()) _exit(5);  // must report the failure
    if (setrlimit(RLIMIT_FSIZE, &old) != 0) _exit(6);
    if (!w->send(frame(3)).is_ok()) _exit(7);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const std::vector<std::string> lines = lines_of(log);
  ASSERT_EQ(lines.size(), 3u) << read_text(log);
  EXPECT_TRUE(parse_candump_line(lines[0]).is_ok()) << lines[0];
  EXPECT_EQ(lines[1].size(), 20u) << "the cut line stays what it is: " << lines[1];
  auto third = parse_candump_line(lines[2]);
  ASSERT_TRUE(third.is_ok()) << lines[2];
  EXPECT_EQ(third->data[0], 3);
}

TEST(CanLogFile, SymlinkIsRefusedAndItsTargetUntouched) {
  const std::string dir = temp_dir("symlink");
  const std::string target = dir + "/precious.txt";
  const std::string link = dir + "/can.log";
  std::ofstream(target) << "keep me\n";
  std::filesystem::create_symlink(target, link);
  auto w = CanLogBus::create_writer(link, "can0");
  ASSERT_FALSE(w.is_ok());
  EXPECT_EQ(w.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(w.status().message().find(link), std::string::npos) << w.status().message();
  EXPECT_NE(w.status().message().find("symlink"), std::string::npos) << w.status().message();
  EXPECT_EQ(read_text(target), "keep me\n");
}

TEST(CanLogFile, AppendsToAnExistingLog) {
  const std::string log = temp_dir("append") + "/can.log";
  std::ofstream(log) << "(1.000000) can0 300#00\n";
  {
    auto w = CanLogBus::create_writer(log, "can0", [] { return 2'000'000ull; });
    ASSERT_TRUE(w.is_ok());
    ASSERT_TRUE(w->send(frame(0)).is_ok());
    ASSERT_TRUE(w->flush().is_ok());
  }
  const std::vector<std::string> lines = lines_of(log);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "(1.000000) can0 300#00");
}

TEST(CanLogFile, ReaderRefusesWhatIsNotAFile) {
  const std::string dir = temp_dir("reader");
  for (const std::string& path : {dir, std::string("/dev/zero")}) {
    auto r = CanLogBus::open_reader(path);
    ASSERT_FALSE(r.is_ok()) << path;
    EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
  }
}

}  // namespace
}  // namespace panonav
