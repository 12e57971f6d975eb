// SPDX-License-Identifier: Apache-2.0
// The configuration files as files: the daemon's YAML (`panonav run --config`) and the sector
// key file (`panonav sectors --config`, `eval --sectors-config`). Whatever the path names is
// refused at once, naming the path and what it is: a folder ("configuration OK" before), a
// device (/dev/zero grew until std::bad_alloc), a FIFO (hung in open()), a file over the bound.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <thread>

#include "app/daemon_config.hpp"
#include "nav/free_space_config.hpp"

namespace panonav::app {
namespace {

using Reader = std::function<Status(const std::string&)>;

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("panonav_config_file_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Both readers, as the tests below run each case through each.
struct Kind {
  const char* name;
  Reader read;
  const char* valid_line;  // a line the format accepts, to pad a file with
};
const Kind kKinds[] = {
    {"yaml", [](const std::string& p) { return read_daemon_config(p).status(); },
     "# a comment line of the daemon's configuration, repeated to make the file large\n"},
    {"sectors", [](const std::string& p) { return nav::read_free_space_config(p).status(); },
     "# a comment line of the sector configuration, repeated to make the file large\n"},
};

void PrintTo(const Kind& k, std::ostream* os) {
  *os << k.name;
}

class ConfigFile : public ::testing::TestWithParam<Kind> {};

TEST_P(ConfigFile, FolderIsRefusedNamingIt) {
  const std::string dir = temp_dir(std::string("folder_") + GetParam().name);
  const Status s = GetParam().read(dir);
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(dir), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("a folder"), std::string::npos) << s.message();
}

TEST_P(ConfigFile, DeviceIsRefusedBeforeReading) {
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = GetParam().read("/dev/zero");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("/dev/zero"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("character device"), std::string::npos) << s.message();
}

// A FIFO with no writer: open() without O_NONBLOCK waits for one forever. A helper opens the
// writer side after 3 s so that a reader that blocks is released (and the test fails on the
// time taken) rather than hanging the suite.
TEST_P(ConfigFile, FifoIsRefusedAtOnce) {
  const std::string path = temp_dir(std::string("fifo_") + GetParam().name) + "/config.fifo";
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  std::atomic<bool> done{false};
  std::thread rescuer([&] {
    for (int i = 0; i < 300 && !done.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!done.load()) std::ofstream(path) << "";
  });
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = GetParam().read(path);
  const auto took = std::chrono::steady_clock::now() - t0;
  done.store(true);
  rescuer.join();
  EXPECT_LT(took, std::chrono::seconds(1)) << "blocked on the FIFO";
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("a FIFO"), std::string::npos) << s.message();
}

// 64 KiB: 25 times the complete example (config/panonav.yaml, every key with comments).
TEST_P(ConfigFile, OversizedFileIsRefusedWithItsSize) {
  const std::string dir = temp_dir(std::string("big_") + GetParam().name);
  const std::string line = GetParam().valid_line;
  const std::size_t bound = 64 * 1024;
  {
    std::ofstream out(dir + "/fits");
    std::size_t n = 0;
    for (; n + line.size() <= bound; n += line.size()) out << line;
    out << std::string(bound - n, '\n');
  }
  ASSERT_EQ(std::filesystem::file_size(dir + "/fits"), bound);
  EXPECT_TRUE(GetParam().read(dir + "/fits").is_ok()) << GetParam().read(dir + "/fits").message();
  { std::ofstream(dir + "/fits", std::ios::app) << "\n"; }
  const Status s = GetParam().read(dir + "/fits");
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(dir + "/fits"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("65537 bytes"), std::string::npos) << s.message();
}

TEST_P(ConfigFile, MissingFileIsNotFound) {
  const Status s = GetParam().read("/nonexistent/panonav.conf");
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("/nonexistent/panonav.conf"), std::string::npos) << s.message();
}

INSTANTIATE_TEST_SUITE_P(Readers, ConfigFile, ::testing::ValuesIn(kKinds),
                         [](const ::testing::TestParamInfo<Kind>& i) { return i.param.name; });

}  // namespace
}  // namespace panonav::app
