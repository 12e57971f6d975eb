// SPDX-License-Identifier: Apache-2.0
// The commands as a user runs them: `panonav replay` over the sample scenes (a summary line
// per frame that agrees with the CAN log, a log that can-utils reads, overlays of the promised
// size) and `panonav run` (a bad configuration refused with its key, SIGTERM and SIGINT ending
// in the stop scan as the last frame and exit status 0).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "can/can_log_bus.hpp"
#include "codecs/image_file.hpp"
#include "common/run_command.hpp"
#include "daemon/test_bus.hpp"
#include "daemon/test_scenes.hpp"

extern char** environ;

namespace panonav_test {
namespace {

const std::string kBin = PANONAV_CLI_PATH;

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("panonav_daemon_cli_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<panonav::CanFrame> read_log(const std::string& path, int* bad) {
  std::ifstream in(path);
  std::vector<panonav::CanFrame> frames;
  std::string line;
  *bad = 0;
  while (std::getline(in, line)) {
    auto f = panonav::parse_candump_line(line);
    if (f.is_ok()) {
      frames.push_back(*f);
    } else {
      ++*bad;
    }
  }
  return frames;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ReplayCli, SummariesLogAndOverlays) {
  const std::string out = temp_dir("replay");
  const auto r =
      panonav::testing::run_command(kBin + " replay --model " + kTinyModel + " --frames " +
                                    kScenes + " --out " + out + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;

  // One line per frame: index, name, latency, nearest obstacle, free count, sector error.
  const std::regex line_re(
      R"(^\[(\d+)\] (\d{6}_rgb\.png): ([0-9.]+) ms, (nearest obstacle ([0-9.]+) m at (-?[0-9.]+) deg|no obstacle), free (\d+)/(\d+), sector error median ([0-9.]+) m mean ([0-9.]+) m$)");
  std::vector<std::smatch> rows;
  std::vector<std::string> lines = lines_of(r.out);
  for (const std::string& l : lines) {
    std::smatch m;
    if (std::regex_match(l, m, line_re)) rows.push_back(m);
  }
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kSceneCount)) << r.out;

  int bad = 0;
  const std::vector<panonav::CanFrame> frames = read_log(out + "/can.log", &bad);
  EXPECT_EQ(bad, 0);
  const Decoded d = decode(frames);
  EXPECT_EQ(d.rejected, 0);
  ASSERT_EQ(d.scans.size(), static_cast<std::size_t>(kSceneCount) + 1);
  EXPECT_EQ(d.statuses.size(), static_cast<std::size_t>(kSceneCount));
  EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan));
  for (int i = 0; i < kSceneCount; ++i) {
    const std::smatch& m = rows[static_cast<std::size_t>(i)];
    EXPECT_EQ(std::stoi(m[1]), i);
    char name[32];
    std::snprintf(name, sizeof name, "%06d_rgb.png", i);
    EXPECT_EQ(m[2].str(), name);
    // The line and the log agree: free count, sector count, the nearest obstacle and where.
    const panonav_can_scan& s = d.scans[static_cast<std::size_t>(i)];
    int free = 0, nearest = -1;
    for (int k = 0; k < s.header.count; ++k) {
      if (s.sectors[k].state == PANONAV_CAN_STATE_FREE) ++free;
      if (s.sectors[k].state == PANONAV_CAN_STATE_OBSTACLE &&
          (nearest < 0 || s.sectors[k].range_cm < s.sectors[nearest].range_cm)) {
        nearest = k;
      }
    }
    EXPECT_EQ(std::stoi(m[7]), free);
    EXPECT_EQ(std::stoi(m[8]), s.header.count);
    if (nearest >= 0) {
      ASSERT_TRUE(m[5].matched) << m[0];
      EXPECT_NEAR(std::stod(m[5]), s.sectors[nearest].range_cm / 100.0, 0.0051) << m[0];
      // Equal ranges may tie; the bearing is one of a sector centre.
      const double bearing = std::stod(m[6]);
      const double step = 360.0 / s.header.count;
      EXPECT_NEAR(std::remainder(bearing, step), 0.0, 0.051) << m[0];
    }
    const double median = std::stod(m[9]);
    EXPECT_TRUE(std::isfinite(median) && median >= 0 && median <= 10.0) << m[0];

    const std::string overlay_path = out + "/" + std::string(name).substr(0, 6) + "_overlay.png";
#ifdef PANONAV_WITH_CAIRO
    auto overlay = panonav::codecs::read_image_file(overlay_path);
    ASSERT_TRUE(overlay.is_ok()) << overlay.status().to_string();
    // One size whatever the model's (app/overlay_renderer.hpp): text stays legible.
    EXPECT_EQ(overlay->width(), 1280);
    EXPECT_EQ(overlay->height(), 720);
#else
    EXPECT_FALSE(std::filesystem::exists(overlay_path)) << "a build without cairo draws none";
#endif
  }
  EXPECT_NE(r.out.find("8 frames: latency p50 "), std::string::npos) << r.out;

  // can-utils reads it: log2asc converts every frame.
  const auto asc =
      panonav::testing::run_command("log2asc -I " + out + "/can.log -O " + out + "/can.asc can0");
  ASSERT_EQ(asc.code, 0) << asc.out;
  std::ifstream a(out + "/can.asc");
  int data_lines = 0;
  for (std::string l; std::getline(a, l);) {
    if (l.find(" Rx ") != std::string::npos) ++data_lines;
  }
  EXPECT_EQ(data_lines, static_cast<int>(frames.size()));
}

// The README's main job: no --model means the shipped int8 default model, whose sectors on the
// sample scenes are within a loose bound that a random or wrong model cannot meet (the
// first demo's int8 file gave a mean of per-scene medians of 0.144 m, its fp32 file 0.228 m).
TEST(ReplayCli, DefaultModelIsTheInt8RoomModel) {
  const std::string out = temp_dir("default_model");
  const auto r = panonav::testing::run_command("cd " + std::string(PANONAV_SOURCE_DIR) + " && " +
                                               kBin + " replay --out " + out + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("models/room-lite-int8.safetensors (256x128"), std::string::npos) << r.out;
  const std::string key = "sector error over 8 scenes: mean of medians ";
  const std::size_t at = r.out.find(key);
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_LT(std::stod(r.out.substr(at + key.size())), 0.35) << r.out;
}

TEST(ReplayCli, CanplayerReplaysTheLog) {
  const int s = socket(PF_CAN, SOCK_RAW, 1);
  if (s < 0) GTEST_SKIP() << "no CAN sockets here (canplayer needs one even for stdout=)";
  close(s);
  const std::string out = temp_dir("canplayer");
  const auto r = panonav::testing::run_command(kBin + " replay --model " + kTinyModel +
                                               " --frames " + kScenes + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto play =
      panonav::testing::run_command("canplayer -t -I " + out + "/can.log stdout=can0");
  ASSERT_EQ(play.code, 0) << play.out;
  int bad = 0;
  EXPECT_EQ(lines_of(play.out).size(), read_log(out + "/can.log", &bad).size());
}

TEST(ReplayCli, PlainFolderWithoutGroundTruth) {
  const std::string dir = temp_dir("plain");
  std::filesystem::create_directories(dir + "/frames");
  std::filesystem::copy_file(scene_path(1, "_rgb.png"), dir + "/frames/b.png");
  std::filesystem::copy_file(scene_path(0, "_rgb.png"), dir + "/frames/a.png");
  const auto r =
      panonav::testing::run_command(kBin + " replay --model " + kTinyModel + " --frames " + dir +
                                    "/frames --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  // Name order, no sector error without a scene JSON.
  const std::regex line_re(R"(^\[(\d)\] ([ab])\.png: [0-9.]+ ms, .*free \d+/72$)");
  std::vector<std::string> names;
  for (const std::string& l : lines_of(r.out)) {
    std::smatch m;
    if (std::regex_match(l, m, line_re)) names.push_back(m[2]);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"})) << r.out;
#ifdef PANONAV_WITH_CAIRO
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/000001_overlay.png"));
#endif
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/index.html"));
}

TEST(ReplayCli, MissingFramesFolderIsAClearError) {
  const auto r =
      panonav::testing::run_command(kBin + " replay --model " + kTinyModel +
                                    " --frames /nonexistent --out " + temp_dir("missing"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent: no such folder of frames"), std::string::npos) << r.out;
}

TEST(RunCli, BadConfigIsRefusedWithItsKey) {
  const std::string dir = temp_dir("badconfig");
  std::ofstream(dir + "/bad.yaml") << "can:\n  base_id: x\n";
  const auto r = panonav::testing::run_command(kBin + " run --config " + dir + "/bad.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bad.yaml: can.base_id: expected an integer 0x0..0x7FC, got \"x\""),
            std::string::npos)
      << r.out;
  const auto ok = panonav::testing::run_command(
      kBin + " run --check --config " + std::string(PANONAV_SOURCE_DIR) + "/config/panonav.yaml");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

// What --config names must be a regular file of at most 64 KiB, refused at once otherwise,
// naming the path and what it is. A folder was "configuration OK", /dev/zero grew until
// std::bad_alloc (the memory limit keeps that from taking the machine) and a FIFO hung.
TEST(RunCli, ConfigThatIsNotAFileIsRefusedAtOnce) {
  const std::string dir = temp_dir("config_kinds");
  const std::string fifo = dir + "/config.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const struct {
    std::string path;
    const char* what;
  } cases[] = {{dir, "is a folder"}, {"/dev/zero", "is a character device"}, {fifo, "is a FIFO"}};
  // The address-space limit guards the machine should the refusal regress; AddressSanitizer
  // reserves terabytes of shadow address space, so a sanitised build runs without it.
#if defined(__SANITIZE_ADDRESS__)
  const std::string limit;
#else
  const std::string limit = "ulimit -v 4000000; ";
#endif
  for (const auto& c : cases) {
    const auto r = panonav::testing::run_command(limit + "timeout 20 " + kBin + " run --config " +
                                                 c.path + " --check");
    EXPECT_EQ(r.code, 1) << c.path << ": " << r.out;
    EXPECT_NE(r.out.find(c.path + ": " + c.what + ", expected a regular file"), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("configuration OK"), std::string::npos) << r.out;
  }
}

// The CAN log is never written through a symlink: refused at start-up, naming the path, the
// link's target untouched.
TEST(RunCli, SymlinkedCanLogIsRefusedAtStartup) {
  const std::string dir = temp_dir("symlinked_log");
  std::ofstream(dir + "/precious") << "keep me\n";
  std::filesystem::create_symlink(dir + "/precious", dir + "/can.log");
  std::ofstream(dir + "/run.yaml") << "camera: {backend: replay, device: " << kScenes << "}\n"
                                   << "model: {path: " << kTinyModel << ", threads: 1}\n"
                                   << "can: {backend: log, log_path: " << dir << "/can.log}\n";
  const auto r =
      panonav::testing::run_command("timeout 60 " + kBin + " run --config " + dir + "/run.yaml");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(dir + "/can.log: is a symlink"), std::string::npos) << r.out;
  std::ifstream in(dir + "/precious");
  const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "keep me\n");
}

TEST(RunCli, PrecisionMustMatchTheWeights) {
  const std::string dir = temp_dir("precision");
  std::ofstream(dir + "/p.yaml") << "camera: {backend: replay, device: " << kScenes << "}\n"
                                 << "model: {path: " << kTinyModel << ", precision: int8}\n"
                                 << "can: {backend: log, log_path: " << dir << "/can.log}\n";
  const auto r = panonav::testing::run_command(kBin + " run --config " + dir + "/p.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("model.precision: the configuration says int8"), std::string::npos) << r.out;
}

// Starts `panonav run`, waits for scans in the log, sends `sig`, and checks the ending. With
// `notify`, the daemon runs as under systemd (NOTIFY_SOCKET, WATCHDOG_USEC) and what it told
// the socket is returned, one message per line.
std::string run_and_signal(int sig, const std::string& name, bool notify = false) {
  const std::string dir = temp_dir(name);
  int sock = -1;
  const std::string sock_path = dir + "/notify.sock";
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  if (notify) {
    sock = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock_path.c_str());
    EXPECT_EQ(bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    env_text.push_back("NOTIFY_SOCKET=" + sock_path);
    env_text.push_back("WATCHDOG_USEC=200000");
  }
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  const std::string frames = dir + "/frames";
  std::filesystem::create_directories(frames);
  for (int i = 0; i < kSceneCount; ++i) {
    std::filesystem::copy_file(
        scene_path(i, "_rgb.png"),
        frames + "/" + std::filesystem::path(scene_path(i, "_rgb.png")).filename().string());
  }
  const std::string log = dir + "/can.log";
  std::ofstream(dir + "/run.yaml")
      << "camera: {backend: replay, device: " << frames << ", loop: true, fps: 30}\n"
      << "model: {path: " << kTinyModel << ", threads: 1}\n"
      << "can: {backend: log, log_path: " << log << ", status_hz: 20}\n"
      << "logging: {stats_period_s: 0.2}\n";
  const std::string out_path = dir + "/stderr.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  const std::string config = dir + "/run.yaml";
  std::vector<char*> argv = {const_cast<char*>(kBin.c_str()), const_cast<char*>("run"),
                             const_cast<char*>("--config"), const_cast<char*>(config.c_str()),
                             nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, kBin.c_str(), &fa, nullptr, argv.data(), env.data()), 0);
  if (pid == 0) return "";
  posix_spawn_file_actions_destroy(&fa);
  // Wait for a few scans (headers at base+1 = 0x301) to be on their way.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    int bad = 0;
    std::size_t headers = 0;
    for (const panonav::CanFrame& f : read_log(log, &bad)) headers += f.id == 0x301 ? 1 : 0;
    if (headers >= 5 || std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Long enough for several 100 ms watchdog pings (half of WATCHDOG_USEC).
  if (notify) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(kill(pid, sig), 0);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  std::string told;
  if (sock >= 0) {
    char buf[512];
    for (ssize_t n; (n = recv(sock, buf, sizeof buf, 0)) > 0;) {
      told.append(buf, static_cast<std::size_t>(n));
      told += '\n';
    }
    close(sock);
  }
  std::ifstream err(out_path);
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find(sig == SIGINT ? "SIGINT: stopping" : "SIGTERM: stopping"), std::string::npos)
      << text;
  EXPECT_NE(text.find("stats "), std::string::npos) << "statistics are logged: " << text;
  // The start-up line says where the frames go: the log, not an interface nothing is sent on.
  EXPECT_NE(text.find(", CAN log " + log + " (as can0)"), std::string::npos) << text;

  int bad = 0;
  const Decoded d = decode(read_log(log, &bad));
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(d.rejected, 0);
  EXPECT_GE(d.scans.size(), 6u);
  EXPECT_FALSE(d.events.empty());
  if (!d.events.empty()) {
    EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan))
        << "the stop scan must be the last frame";
  }
  for (std::size_t i = 0; i + 1 < d.scans.size(); ++i) EXPECT_FALSE(is_stop(d.scans[i]));
  return told;
}

TEST(RunCli, SigtermSendsTheStopScanLastAndExitsZero) {
  run_and_signal(SIGTERM, "sigterm");
}
TEST(RunCli, SigintSendsTheStopScanLastAndExitsZero) {
  run_and_signal(SIGINT, "sigint");
}

#ifdef PANONAV_WITH_SYSTEMD
// As systemd runs it (Type=notify, WatchdogSec=): ready once running, watchdog pings while
// scans go out, stopping on the signal.
TEST(RunCli, TellsSystemdReadyWatchdogAndStopping) {
  const std::string told = run_and_signal(SIGTERM, "notify", true);
  EXPECT_EQ(told.rfind("READY=1\nSTATUS=running: camera replay", 0), 0u) << told;
  std::size_t pings = 0;
  for (std::size_t at = told.find("WATCHDOG=1"); at != std::string::npos;
       at = told.find("WATCHDOG=1", at + 1)) {
    ++pings;
  }
  EXPECT_GE(pings, 2u) << told;
  EXPECT_NE(told.find("STOPPING=1"), std::string::npos) << told;
  EXPECT_GT(told.find("STOPPING=1"), told.rfind("WATCHDOG=1")) << told;
}
#endif

}  // namespace
}  // namespace panonav_test

namespace panonav_test {
namespace {

// config/replay.yaml as its header says to run it, from a checkout (here a folder whose data/
// and models/ are the source tree's): frames from the sample scenes, CAN frames into
// out/run/can.log (its folder made), a stats line each second, the STOP scan last on Ctrl-C.
TEST(RunCli, TheReplayConfigurationRunsAnywhere) {
  const std::string dir = temp_dir("replay_yaml");
  const std::string src = PANONAV_SOURCE_DIR;
  std::filesystem::create_directory_symlink(src + "/data", dir + "/data");
  std::filesystem::create_directory_symlink(src + "/models", dir + "/models");
  const auto r = panonav::testing::run_command("cd " + dir + " && timeout -s INT 3 " + kBin +
                                               " run --config " + src + "/config/replay.yaml");
  // timeout(1) exits 124 when it had to send the signal; the daemon's own status is not seen.
  EXPECT_EQ(r.code, 124) << r.out;
  EXPECT_NE(r.out.find("running: camera replay data/scenes, model "
                       "models/room-lite-int8.safetensors"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("CAN log out/run/can.log (as can0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stats 1.0 s: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SIGINT: stopping"), std::string::npos) << r.out;
  int bad = 0;
  const Decoded d = decode(read_log(dir + "/out/run/can.log", &bad));
  EXPECT_EQ(bad, 0);
  ASSERT_GE(d.scans.size(), 5u) << r.out;
  ASSERT_FALSE(d.events.empty());
  EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan));
}

}  // namespace
}  // namespace panonav_test
