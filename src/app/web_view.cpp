// SPDX-License-Identifier: Apache-2.0
// cpp-httplib (docs/DEPENDENCIES.md) serves the requests on a fixed pool; everything a request
// reads is a snapshot the renderer thread made, handed over under one mutex that the control
// path never takes. Every thread here runs under SCHED_IDLE, below the pipeline's.
#include "app/web_view.hpp"

#include <httplib.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "app/sectors_report.hpp"
#include "app/web_page.hpp"
#include "codecs/image_file.hpp"

namespace panonav::app {
namespace {

// The view's threads run only on CPU time the pipeline leaves: SCHED_IDLE (Linux, per thread),
// else nice 19. Failure (a seccomp filter, another OS) only costs that priority, so it is not
// an error.
void lower_this_threads_priority() {
  sched_param p{};
  if (sched_setscheduler(0, SCHED_IDLE, &p) != 0) {
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
  }
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// httplib's own pool queues without bound; this one runs a connection on the accepting thread
// once `max_queued` wait, which stops accepting until it is done: the excess waits in the
// kernel's listen backlog instead of in our memory.
class BoundedPool final : public httplib::TaskQueue {
 public:
  BoundedPool(int threads, int max_queued) : max_queued_(static_cast<std::size_t>(max_queued)) {
    for (int i = 0; i < threads; ++i) {
      threads_.emplace_back([this] {
        lower_this_threads_priority();
        work();
      });
    }
  }
  ~BoundedPool() override = default;

  void enqueue(std::function<void()> fn) override {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (jobs_.size() < max_queued_) {
        jobs_.push_back(std::move(fn));
        cv_.notify_one();
        return;
      }
    }
    fn();
  }

  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      fn();
    }
  }

  std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  bool stop_ = false;
};

std::string sectors_document(const ViewFrame& f) {
  char extra[128];
  std::snprintf(extra, sizeof extra, "\"sequence\": %llu, \"timestamp_ns\": %lld, ",
                static_cast<unsigned long long>(f.sequence), static_cast<long long>(f.camera_ns));
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  if (out == nullptr) return {};
  const nav::FreeSpaceDiagnostics none{};
  write_sectors_json(out, f.scan, f.has_diagnostics ? f.diagnostics : none, extra);
  std::fclose(out);
  std::string doc(buf, size);
  std::free(buf);
  return doc;
}

}  // namespace

struct WebView::State {
  WebConfig config;
  WebSources sources;
  WebLimits limits;
  httplib::Server server;
  int port = 0;
  std::thread listener, renderer;
  std::atomic<bool> stopping{false};
  std::atomic<std::int64_t> overlay_asked_ns{0};
  std::atomic<int> streams{0};

  std::mutex mutex;  // guards the snapshot below
  std::condition_variable fresh;
  std::shared_ptr<const std::string> jpeg, sectors;
  std::uint64_t jpeg_count = 0;

  bool authorised(const httplib::Request& req) const {
    if (config.token.empty()) return true;
    if (req.get_param_value("token") == config.token) return true;
    return req.get_header_value("Authorization") == "Bearer " + config.token;
  }

  void ask_for_overlay() { overlay_asked_ns.store(steady_ns(), std::memory_order_relaxed); }

  // The newest overlay after `after` (a jpeg_count), waiting up to `wait`; null when none came.
  std::shared_ptr<const std::string> next_jpeg(std::uint64_t after, std::chrono::milliseconds wait,
                                               std::uint64_t* count) {
    std::unique_lock<std::mutex> lock(mutex);
    fresh.wait_for(lock, wait, [&] { return stopping.load() || jpeg_count > after; });
    if (jpeg_count <= after) return nullptr;
    *count = jpeg_count;
    return jpeg;
  }

  void render_loop();
  void routes();
};

// Woken by each offer, so that an overlay is drawn right after the frame it shows, in the
// pipeline's idle time before the next frame, at most max_fps times a second.
void WebView::State::render_loop() {
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / config.max_fps));
  std::int64_t last_render_ns = 0;
  RgbImage image;
  std::vector<std::uint8_t> encoded;
  while (!stopping.load()) {
    const std::uint32_t seen = sources.tap->wake_count();
    const std::int64_t now = steady_ns();
    const std::int64_t idle_ns = std::int64_t{limits.overlay_idle_ms} * 1000000;
    const bool watched = now - overlay_asked_ns.load(std::memory_order_relaxed) < idle_ns;
    sources.tap->want_pixels(watched);
    if (!sources.tap->take()) {
      sources.tap->wait(seen);
      continue;
    }
    const ViewFrame& f = sources.tap->frame();
    auto doc = std::make_shared<const std::string>(sectors_document(f));
    std::shared_ptr<const std::string> picture;
    if (watched && f.has_pixels && sources.render && now - last_render_ns >= period.count()) {
      last_render_ns = now;
      if (sources.render(f, image).is_ok() &&
          codecs::encode_jpeg(image.view(), config.jpeg_quality, encoded).is_ok()) {
        picture = std::make_shared<const std::string>(encoded.begin(), encoded.end());
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    sectors = std::move(doc);
    if (picture) {
      jpeg = std::move(picture);
      ++jpeg_count;
    }
    fresh.notify_all();
  }
}

void WebView::State::routes() {
  using httplib::Request;
  using httplib::Response;
  server.set_pre_routing_handler([this](const Request& req, Response& res) {
    if (authorised(req)) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 401;
    res.set_header("WWW-Authenticate", "Bearer");
    res.set_content("a token is required: ?token=... or Authorization: Bearer ...\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  server.set_exception_handler([](const Request&, Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content("internal error\n", "text/plain");
  });
  server.Get("/", [](const Request&, Response& res) {
    res.set_content(web_page_html(), "text/html; charset=utf-8");
  });
  server.Get("/sectors.json", [this](const Request&, Response& res) {
    std::shared_ptr<const std::string> doc;
    {
      std::lock_guard<std::mutex> lock(mutex);
      doc = sectors;
    }
    res.set_header("Cache-Control", "no-store");
    if (!doc) {
      res.status = 503;
      res.set_content("no scan yet\n", "text/plain");
      return;
    }
    res.set_content(*doc, "application/json");
  });
  server.Get("/overlay.jpg", [this](const Request&, Response& res) {
    ask_for_overlay();
    std::uint64_t count = 0;
    // The newest one there is, else the first one rendered from now on.
    std::shared_ptr<const std::string> picture;
    {
      std::lock_guard<std::mutex> lock(mutex);
      picture = jpeg;
    }
    if (!picture) picture = next_jpeg(0, std::chrono::milliseconds(limits.timeout_ms), &count);
    res.set_header("Cache-Control", "no-store");
    if (!picture) {
      res.status = 503;
      res.set_content("no overlay yet\n", "text/plain");
      return;
    }
    res.set_content(*picture, "image/jpeg");
  });
  server.Get("/stream.mjpg", [this](const Request&, Response& res) {
    if (streams.fetch_add(1) >= limits.max_streams) {
      streams.fetch_sub(1);
      res.status = 503;
      res.set_content("too many streams\n", "text/plain");
      return;
    }
    auto last = std::make_shared<std::uint64_t>(0);
    res.set_header("Cache-Control", "no-store");
    res.set_content_provider(
        "multipart/x-mixed-replace; boundary=panonavframe",
        [this, last](std::size_t, httplib::DataSink& sink) {
          ask_for_overlay();
          std::uint64_t count = 0;
          auto picture = next_jpeg(*last, std::chrono::milliseconds(500), &count);
          if (stopping.load()) return false;
          if (!picture) return true;  // nothing new yet: httplib calls again
          *last = count;
          char head[128];
          const int n = std::snprintf(head, sizeof head,
                                      "--panonavframe\r\nContent-Type: image/jpeg\r\n"
                                      "Content-Length: %zu\r\n\r\n",
                                      picture->size());
          return sink.write(head, static_cast<std::size_t>(n)) &&
                 sink.write(picture->data(), picture->size()) && sink.write("\r\n", 2);
        },
        [this](bool) { streams.fetch_sub(1); });
  });
  server.Get("/metrics", [this](const Request&, Response& res) {
    LatencyHistogram::Snapshot latency;
    sources.latency(&latency);
    std::string text;
    write_metrics(sources.stats(), latency, sources.build, text);
    res.set_content(text, "text/plain; version=0.0.4; charset=utf-8");
  });
  server.Get("/healthz", [this](const Request&, Response& res) {
    const PipelineStats s = sources.stats();
    const bool alive = sources.alive();
    if (alive && s.faults == 0) {
      res.set_content("ok\n", "text/plain");
      return;
    }
    res.status = 503;
    res.set_content(std::string(alive ? "" : "no scan within the stall time; ") + "faults 0x" +
                        std::to_string(s.faults) + "\n",
                    "text/plain");
  });
}

Result<std::unique_ptr<WebView>> WebView::start(const WebConfig& config, WebSources sources,
                                                WebLimits limits) {
  if (sources.tap == nullptr || !sources.stats || !sources.latency || !sources.alive) {
    return invalid_argument("web view: the pipeline's sources are missing");
  }
  if (!(config.max_fps > 0.0)) return invalid_argument("web.max_fps must be above 0");
  auto state = std::make_unique<State>();
  state->config = config;
  state->sources = std::move(sources);
  state->limits = limits;
  const int workers = limits.workers, queued = limits.max_queued;
  state->server.new_task_queue = [workers, queued] { return new BoundedPool(workers, queued); };
  const std::chrono::milliseconds timeout(limits.timeout_ms);
  state->server.set_read_timeout(timeout);
  state->server.set_write_timeout(timeout);
  state->server.set_keep_alive_max_count(20);
  // httplib waits this long (whole seconds) for a connection's first request as well as for the
  // next one, so it bounds how long a silent client holds a worker.
  state->server.set_keep_alive_timeout(std::max(1, (limits.timeout_ms + 999) / 1000));
  state->server.set_payload_max_length(64 * 1024);
  state->routes();
  const std::string where = config.host + ":" + std::to_string(config.port);
  if (config.port == 0) {
    state->port = state->server.bind_to_any_port(config.host);
    if (state->port <= 0) return io_error("web view: cannot listen on " + config.host);
  } else {
    if (!state->server.bind_to_port(config.host, config.port)) {
      return io_error("web view: cannot listen on " + where +
                      " (address in use, not this machine's, or a port below 1024 without the "
                      "capability)");
    }
    state->port = config.port;
  }
  State* s = state.get();
  state->listener = std::thread([s] {
    lower_this_threads_priority();
    s->server.listen_after_bind();
  });
  state->renderer = std::thread([s] {
    lower_this_threads_priority();
    s->render_loop();
  });
  return std::unique_ptr<WebView>(new WebView(std::move(state)));
}

WebView::WebView(std::unique_ptr<State> state) : state_(std::move(state)) {}

WebView::~WebView() {
  stop();
}

void WebView::stop() {
  if (!state_ || state_->stopping.exchange(true)) return;
  state_->fresh.notify_all();
  state_->sources.tap->wake();
  state_->server.stop();
  if (state_->listener.joinable()) state_->listener.join();
  if (state_->renderer.joinable()) state_->renderer.join();
}

int WebView::port() const {
  return state_->port;
}

std::string WebView::url() const {
  const bool v6 = state_->config.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + state_->config.host + "]" : state_->config.host) + ":" +
         std::to_string(state_->port) + "/";
}

}  // namespace panonav::app
