// SPDX-License-Identifier: Apache-2.0
// The live view against its sources: each endpoint's content checked against what was offered
// (the scan's ranges in /sectors.json, the rendered colour in the JPEGs, the counters in
// /metrics parsed as Prometheus text), the token, the web section of the configuration, and
// that stalled clients neither block the offering thread nor keep the server from answering.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/daemon_config.hpp"
#include "app/view_tap.hpp"
#include "app/web_view.hpp"
#include "codecs/image_file.hpp"
#include "model/json.hpp"

namespace panonav::app {
namespace {

using namespace std::chrono_literals;

constexpr int kW = 16, kH = 8;
constexpr std::uint8_t kRed = 200, kGreen = 40, kBlue = 90;

SectorScan test_scan(float base) {
  SectorScan s;
  s.count = 8;
  s.angle_increment_rad = static_cast<float>(2.0 * M_PI / 8);
  for (int i = 0; i < 8; ++i) {
    s.sectors[static_cast<std::size_t>(i)] = {
        base + static_cast<float>(i), i == 3 ? SectorState::kUnknown : SectorState::kObstacle};
  }
  return s;
}

// A view over a tap that a background thread keeps offering to, like the inference thread.
class WebViewTest : public ::testing::Test {
 protected:
  void start(WebConfig config = {}, WebLimits limits = {}) {
    tap_ = ViewTap::create(kW, kH).value();
    config.enabled = true;
    config.host = "127.0.0.1";
    config.port = 0;
    config.max_fps = 50;
    stats_.frames_inferred = 1234;
    stats_.scans_sent = 1200;
    stats_.camera_dropped = 5;
    stats_.overwritten = 2;
    stats_.depth_scale = 1.25f;
    WebSources src;
    src.tap = tap_.get();
    src.stats = [this] { return stats_; };
    src.latency = [](LatencyHistogram::Snapshot* out) {
      LatencyHistogram h;
      for (int ms : {3, 8, 12, 40, 250}) h.add(std::int64_t{ms} * 1000000);
      h.snapshot(out);
    };
    src.alive = [this] { return alive_.load(); };
    src.build = {"9.9.9", "models/x \"y\".safetensors", "avx2", "int8"};
    src.render = [](const ViewFrame&, RgbImage& image) {
      if (image.width() != 64) image = RgbImage::create(64, 32).value();
      for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 64; ++x) {
          std::uint8_t* p = image.data() + image.row_stride() * static_cast<std::size_t>(y) + 3 * x;
          p[0] = kRed;
          p[1] = kGreen;
          p[2] = kBlue;
        }
      }
      return Status::ok();
    };
    auto web = WebView::start(config, std::move(src), limits);
    ASSERT_TRUE(web.is_ok()) << web.status().to_string();
    web_ = std::move(*web);
    feeder_ = std::thread([this] {
      std::vector<float> input(kW * kH * 3, 0.5f), depth(kW * kH, 2.0f);
      std::vector<std::uint8_t> labels(kW * kH, 9);
      InferenceOutputs out;
      out.depth = depth.data();
      out.labels = labels.data();
      out.width = kW;
      out.height = kH;
      const SectorScan scan = test_scan(0.5f);
      while (!stop_.load()) {
        const auto t0 = std::chrono::steady_clock::now();
        tap_->offer(input.data(), &out, scan, nullptr, 42, 7.5);
        const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::steady_clock::now() - t0)
                            .count();
        slowest_offer_us_.store(std::max<long long>(slowest_offer_us_.load(), us));
        std::this_thread::sleep_for(5ms);
      }
    });
  }
  void TearDown() override {
    stop_.store(true);
    if (feeder_.joinable()) feeder_.join();
    if (web_) web_->stop();
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", web_->port());
    c.set_read_timeout(5, 0);
    return c;
  }

  std::unique_ptr<ViewTap> tap_;
  std::unique_ptr<WebView> web_;
  PipelineStats stats_;
  std::atomic<bool> alive_{true};
  std::atomic<bool> stop_{false};
  std::atomic<long long> slowest_offer_us_{0};
  std::thread feeder_;
};

// GET `path` until it answers 200 (the first results take a renderer period to appear).
httplib::Result get_ok(httplib::Client& c, const std::string& path) {
  for (int i = 0;; ++i) {
    auto r = c.Get(path);
    if ((r && r->status == 200) || i == 50) return r;
    std::this_thread::sleep_for(50ms);
  }
}

TEST_F(WebViewTest, SectorsJsonIsTheOfferedScan) {
  start();
  auto c = client();
  auto r = get_ok(c, "/sectors.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  auto doc = json::parse(r->body);
  ASSERT_TRUE(doc.is_ok()) << doc.status().to_string() << "\n" << r->body;
  const json::Value* sectors = doc->find("sectors");
  ASSERT_NE(sectors, nullptr);
  ASSERT_EQ(sectors->items().size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const json::Value& s = sectors->items()[i];
    if (i == 3) {
      EXPECT_EQ(s.find("state")->text(), "unknown");
      EXPECT_TRUE(s.find("range_m")->is_null());
    } else {
      EXPECT_EQ(s.find("state")->text(), "obstacle");
      EXPECT_NEAR(s.find("range_m")->as_double(), 0.5 + static_cast<double>(i), 1e-4);
    }
    EXPECT_NEAR(s.find("angle_deg")->as_double(), 45.0 * static_cast<double>(i), 1e-3);
  }
  EXPECT_EQ(*doc->find("timestamp_ns")->as_int64(), 42);
  EXPECT_NE(doc->find("sequence"), nullptr);
}

TEST_F(WebViewTest, OverlayAndStreamCarryTheRenderedPicture) {
  start();
  auto c = client();
  auto r = get_ok(c, "/overlay.jpg");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/jpeg");
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(r->body.data()),
                                            r->body.size());
  auto image = codecs::decode_image(bytes, "overlay.jpg");
  ASSERT_TRUE(image.is_ok()) << image.status().to_string();
  EXPECT_EQ(image->width(), 64);
  EXPECT_EQ(image->height(), 32);
  const std::uint8_t* p = image->data() + image->row_stride() * 16 + 3 * 32;
  EXPECT_NEAR(p[0], kRed, 8);
  EXPECT_NEAR(p[1], kGreen, 8);
  EXPECT_NEAR(p[2], kBlue, 8);

  // Three parts of the stream, each a whole JPEG of the announced length.
  std::string got;
  int parts = 0;
  auto s = c.Get("/stream.mjpg", [&](const char* data, std::size_t n) {
    got.append(data, n);
    for (;;) {
      const std::size_t head = got.find("--panonavframe\r\n");
      const std::size_t len_at = got.find("Content-Length: ", head);
      const std::size_t body = got.find("\r\n\r\n", len_at);
      if (head == std::string::npos || len_at == std::string::npos || body == std::string::npos) {
        break;
      }
      const std::size_t len = std::stoul(got.substr(len_at + 16));
      if (got.size() < body + 4 + len) break;
      const std::string jpeg = got.substr(body + 4, len);
      EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
      EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xD8);
      got.erase(0, body + 4 + len);
      ++parts;
    }
    return parts < 3;
  });
  EXPECT_EQ(parts, 3);
}

TEST_F(WebViewTest, MetricsAreWellFormedPrometheusText) {
  start();
  auto c = client();
  auto r = c.Get("/metrics");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/plain; version=0.0.4", 0), 0u);
  // Every sample line: a metric name, optional labels with quoted values, a number.
  const std::regex sample(
      R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-zA-Z_][a-zA-Z0-9_]*="([^"\\]|\\.)*",?)*\})? (-?[0-9.e+]+|\+Inf|NaN)$)");
  std::istringstream lines(r->body);
  std::string line;
  std::map<std::string, std::string> values;
  std::vector<double> buckets;
  while (std::getline(lines, line)) {
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) continue;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, sample)) << line;
    values[line.substr(0, line.rfind(' '))] = line.substr(line.rfind(' ') + 1);
    if (m[1] == "panonav_latency_seconds_bucket")
      buckets.push_back(std::stod(values.rbegin()->second));
  }
  EXPECT_EQ(values["panonav_frames_inferred_total"], "1234");
  EXPECT_EQ(values["panonav_scans_sent_total"], "1200");
  EXPECT_EQ(values["panonav_frames_dropped_total"], "7");
  EXPECT_EQ(values["panonav_depth_scale"], "1.25");
  EXPECT_EQ(values["panonav_latency_seconds_count"], "5");
  EXPECT_NEAR(std::stod(values["panonav_latency_seconds_sum"]), 0.313, 1e-6);
  EXPECT_EQ(values["panonav_latency_seconds_bucket{le=\"0.005\"}"], "1");
  EXPECT_EQ(values["panonav_latency_seconds_bucket{le=\"0.01\"}"], "2");
  EXPECT_EQ(values["panonav_latency_seconds_bucket{le=\"0.3\"}"], "5");
  EXPECT_EQ(values["panonav_latency_seconds_bucket{le=\"+Inf\"}"], "5");
  for (std::size_t i = 1; i < buckets.size(); ++i) EXPECT_LE(buckets[i - 1], buckets[i]);
  EXPECT_EQ(
      values.count("panonav_build_info{version=\"9.9.9\",model=\"models/x \\\"y\\\".safetensors\","
                   "isa=\"avx2\",precision=\"int8\"}"),
      1u);
}

TEST_F(WebViewTest, HealthzFollowsTheFaults) {
  start();
  auto c = client();
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  alive_.store(false);
  r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_NE(r->body.find("stall"), std::string::npos) << r->body;
}

TEST_F(WebViewTest, ATokenIsRequiredWhenSet) {
  WebConfig config;
  config.token = "0123456789abcdef-token";
  start(config);
  auto c = client();
  auto r = c.Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  r = c.Get("/metrics?token=0123456789abcdef-token");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = c.Get("/healthz", {{"Authorization", "Bearer 0123456789abcdef-token"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = c.Get("/healthz", {{"Authorization", "Bearer wrong"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
}

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// More silent connections than workers, and a stream that is never read:
// the offering thread never waits meanwhile, a second stream is refused, and once the silent
// clients go the server answers at once. (While they stay, a fixed pool is slow by design:
// each holds a worker for one timeout; what they cannot do is reach the pipeline or memory.)
TEST_F(WebViewTest, StalledClientsBlockNothing) {
  WebLimits limits;
  limits.workers = 2;
  limits.max_streams = 1;
  limits.timeout_ms = 300;
  start({}, limits);
  std::vector<int> silent;
  for (int i = 0; i < 12; ++i) {
    const int fd = connect_to(web_->port());
    ASSERT_GE(fd, 0);
    silent.push_back(fd);
  }
  // A stream whose client never reads.
  const int reader = connect_to(web_->port());
  ASSERT_GE(reader, 0);
  const std::string req = "GET /stream.mjpg HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_EQ(::write(reader, req.data(), req.size()), static_cast<ssize_t>(req.size()));
  std::this_thread::sleep_for(1500ms);
  EXPECT_LT(slowest_offer_us_.load(), 20000) << "offer() waited on the view";
  for (int fd : silent) ::close(fd);
  auto c = client();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = c.Get("/healthz");
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r) << "no answer while stalled clients were connected";
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(waited, 5.0);
  auto refused = c.Get("/stream.mjpg");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503) << "a second stream beyond max_streams";
  ::close(reader);
}

TEST(WebConfig, TheSectionParsesAndGuardsTheNetwork) {
  auto c = parse_daemon_config("web:\n  enabled: true\n", "t.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  EXPECT_TRUE(c->web.enabled);
  EXPECT_EQ(c->web.host, "127.0.0.1");
  EXPECT_EQ(c->web.port, 8080);
  c = parse_daemon_config("web:\n  enabled: true\n  listen: \"[::1]:9000\"\n", "t.yaml");
  ASSERT_TRUE(c.is_ok()) << c.status().to_string();
  EXPECT_EQ(c->web.host, "::1");
  EXPECT_EQ(c->web.port, 9000);
  auto open = parse_daemon_config("web:\n  enabled: true\n  listen: 0.0.0.0:8080\n", "t.yaml");
  ASSERT_FALSE(open.is_ok());
  EXPECT_NE(open.status().message().find("web.token"), std::string::npos)
      << open.status().message();
  auto with = parse_daemon_config(
      "web:\n  enabled: true\n  listen: 0.0.0.0:8080\n  token: a-long-enough-token\n", "t.yaml");
  EXPECT_TRUE(with.is_ok()) << with.status().to_string();
  auto bad_port = parse_daemon_config("web:\n  listen: 127.0.0.1:99999\n", "t.yaml");
  EXPECT_FALSE(bad_port.is_ok());
  auto short_token = parse_daemon_config("web:\n  token: short\n", "t.yaml");
  EXPECT_FALSE(short_token.is_ok());
}

}  // namespace
}  // namespace panonav::app
