// SPDX-License-Identifier: Apache-2.0
// `panonav run --config FILE [--check]`: the daemon. Reads and checks the configuration, applies
// the real-time settings, loads the model, opens camera and CAN, runs the pipeline until SIGINT
// or SIGTERM (or the end of a replayed stream), then sends the stop scan, flushes and exits 0.
// Under systemd (Type=notify) it reports readiness and feeds the watchdog while scans go out.
// --check stops after the configuration has been read and checked.
#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/daemon_backends.hpp"
#include "app/daemon_config.hpp"
#include "app/perception.hpp"
#include "app/pipeline.hpp"
#include "app/realtime.hpp"
#include "app/systemd_notify.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

PipelineOptions pipeline_options(const DaemonConfig& c) {
  PipelineOptions o;
  o.camera_timeout = std::chrono::milliseconds(c.camera.timeout_ms);
  o.camera_clock_monotonic = camera_clock_is_monotonic(c.camera.backend);
  o.filter = c.camera.filter;
  o.can.base_id = c.can.base_id;
  o.can.fd = c.can.fd;
  o.tx_timeout = std::chrono::milliseconds(c.can.tx_timeout_ms);
  o.status_hz = c.can.status_hz;
  o.latency_budget = std::chrono::milliseconds(c.health.latency_budget_ms);
  o.stall = std::chrono::milliseconds(c.health.stall_ms);
  o.stats_period_s = c.logging.stats_period_s;
  o.log = [](const char* line) {
    std::fprintf(stderr, "panonav: %s\n", line);
    std::fflush(stderr);
  };
  return o;
}

Status check_precision(const DaemonConfig& c, const Model& model) {
  if (model.config().precision != c.model.precision) {
    return invalid_argument("model.precision: the configuration says " + c.model.precision +
                            " but " + c.model.path + " holds " + model.config().precision +
                            " weights");
  }
  return Status::ok();
}

}  // namespace

int cmd_run(const Args& args) {
  auto config = read_daemon_config(args.get("config"));
  if (!config) return fail(config.status());
  if (args.flag("check")) {
    std::printf("%s: configuration OK\n", args.get("config").c_str());
    return 0;
  }

  // Signals are taken by sigtimedwait in this thread only: block them before any thread starts
  // so that every thread inherits the mask and none is interrupted in a camera or CAN call.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  if (Status s = apply_realtime(config->realtime); !s.is_ok()) return fail(s);
  auto model = Model::load(config->model.path);
  if (!model) return fail(model.status());
  if (Status s = check_precision(*config, *model); !s.is_ok()) return fail(s);
  EngineOptions eo;
  eo.threads = config->model.threads;
  eo.isa = config->model.isa;
  auto engine = Engine::create(*model, eo);
  if (!engine) return fail(engine.status());
  auto camera = open_camera(config->camera);
  if (!camera) return fail(camera.status());
  auto bus = open_can_bus(config->can);
  if (!bus) return fail(bus.status());
  PipelineOptions po = pipeline_options(*config);
  po.flush = bus->flush;
  auto perception = Perception::create(*engine, config->free_space);
  if (!perception) return fail(perception.status());
  auto pipeline = Pipeline::create(**camera, *perception, *bus->bus, po);
  if (!pipeline) return fail(pipeline.status());
  if (Status s = (*pipeline)->start(); !s.is_ok()) return fail(s);

  char ready[256];
  std::snprintf(ready, sizeof ready, "running: camera %s %s, model %s (%d thread(s), %s), CAN %s",
                camera_backend_name(config->camera.backend), config->camera.device.c_str(),
                config->model.path.c_str(), engine->threads(), engine->isa_name(),
                config->can.interface.c_str());
  std::fprintf(stderr, "panonav: %s\n", ready);
  notify_ready(ready);

  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto watchdog = watchdog_interval();
  auto last_ping = started;
  const timespec poll{0, 50 * 1000 * 1000};
  for (;;) {
    siginfo_t info;
    const int sig = sigtimedwait(&signals, &info, &poll);
    if (sig == SIGINT || sig == SIGTERM) {
      std::fprintf(stderr, "panonav: %s: stopping\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
      break;
    }
    if ((*pipeline)->finished()) {
      std::fprintf(stderr, "panonav: the camera stream ended: stopping\n");
      break;
    }
    // A pipeline that sends no scans any more must not keep the watchdog quiet.
    if (watchdog.count() > 0 && Clock::now() - last_ping >= watchdog && (*pipeline)->alive()) {
      notify_watchdog();
      last_ping = Clock::now();
    }
  }
  notify_stopping();
  const Status stopped = (*pipeline)->stop();
  LatencyHistogram::Snapshot all;
  (*pipeline)->latency(&all);
  const double secs = std::chrono::duration<double>(Clock::now() - started).count();
  char line[Pipeline::kLineBytes];
  Pipeline::describe((*pipeline)->stats(), PipelineStats{}, secs, all, line);
  std::fprintf(stderr, "panonav: total %s\n", line);
  if (!stopped.is_ok()) return fail(stopped);
  return 0;
}

}  // namespace panonav::app
