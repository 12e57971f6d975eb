// SPDX-License-Identifier: Apache-2.0
// `panonav run --config FILE [--check]`: the daemon. Reads and checks the configuration, applies
// the real-time settings, loads the model, opens camera and CAN, runs the pipeline until a
// signal stops it (daemon_signals.hpp: SIGTERM, SIGINT, SIGHUP exit 0; the other terminating
// signals exit 128 + N) or a replayed stream ends, then sends the stop scan, flushes and exits.
// Under systemd (Type=notify) it reports readiness and feeds the watchdog while scans go out.
// --check stops after the configuration has been read and checked.
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/daemon_backends.hpp"
#include "app/daemon_config.hpp"
#include "app/daemon_signals.hpp"
#include "app/daemon_web.hpp"
#include "app/log_queue.hpp"
#include "app/perception.hpp"
#include "app/pipeline.hpp"
#include "app/realtime.hpp"
#include "app/self_mask_file.hpp"
#include "app/systemd_notify.hpp"
#include "kernels/dispatch.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav::app {
namespace {

// Time to write the last lines once stopped, if the stream is slow; a stalled one is given up.
constexpr std::chrono::milliseconds kLogPatience{1000};

PipelineOptions pipeline_options(const DaemonConfig& c, LogQueue& log) {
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
  o.log = [&log](const char* line) { log.post(line); };
  return o;
}

// "stats <seconds since start>: ..." into `out` (Pipeline::kLineBytes).
void describe_since_start(const Pipeline& pipeline, std::chrono::steady_clock::time_point started,
                          LatencyHistogram::Snapshot& all, char* out) {
  pipeline.latency(&all);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  Pipeline::describe(pipeline.stats(), PipelineStats{}, secs, all, out);
}

std::string sender_of(pid_t pid) {
  return pid > 0 ? " (sent by pid " + std::to_string(pid) + ")" : "";
}

Status check_precision(const DaemonConfig& c, const Model& model) {
  if (model.config().precision != c.model.precision) {
    return invalid_argument("model.precision: the configuration says " +
                            std::string(precision_name(c.model.precision)) + " but " +
                            c.model.path + " holds " + precision_name(model.config().precision) +
                            " weights");
  }
  return Status::ok();
}

}  // namespace

int cmd_run(const Args& args) {
  auto config = read_daemon_config(args.get("config"));
  if (!config) return fail(config.status());
  if (args.flag("check")) {
    // The files it names that can be checked without the model: the mask image.
    if (!config->free_space.self_mask_image.empty()) {
      if (Status s = check_self_mask_file(config->free_space.self_mask_image); !s) return fail(s);
    }
    std::printf("%s: configuration OK\n", args.get("config").c_str());
    return 0;
  }

  // Signals are taken by sigtimedwait in this thread only: blocked before any thread starts so
  // that every thread inherits the mask and none is interrupted in a camera or CAN call.
  auto signals = DaemonSignals::install();
  if (!signals) return fail(signals.status());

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
  // From here on every line goes through the queue: no thread waits on stderr.
  LogQueue log(STDERR_FILENO, "panonav: ");
  if (Status s = log.start(); !s.is_ok()) return fail(s);
  PipelineOptions po = pipeline_options(*config, log);
  po.flush = [raw = bus->get()] { return raw->flush(); };
  if (auto isa = kernels::parse_isa(engine->isa_name())) po.isa = *isa;
  auto perception = Perception::create(*engine, config->free_space);
  if (!perception) return fail(perception.status());
  std::unique_ptr<ViewTap> tap;
  if (config->web.enabled) {
    auto made = ViewTap::create(model->config().input_w, model->config().input_h);
    if (!made) return fail(made.status());
    tap = std::move(*made);
    po.view_tap = tap.get();
  }
  auto pipeline = Pipeline::create(**camera, *perception, **bus, po);
  if (!pipeline) return fail(pipeline.status());
  if (Status s = (*pipeline)->start(); !s.is_ok()) return fail(s);
  std::unique_ptr<WebView> web;
  if (tap) {
    auto started = start_daemon_web_view(*config, *engine, **pipeline, *tap, program_version());
    if (!started) {
      (void)(*pipeline)->stop();  // the STOP scan still goes out
      log.close(kLogPatience);
      return fail(started.status());
    }
    web = std::move(*started);
  }

  const std::string ready =
      "running: camera " + std::string(camera_backend_name(config->camera.backend)) + " " +
      config->camera.device + ", model " + config->model.path + " (" +
      std::to_string(engine->threads()) + " thread(s), " + engine->isa_name() + "), CAN " +
      can_destination(config->can) + (web ? ", web view " + web->url() : "");
  log.post(ready.c_str());
  notify_ready(ready.c_str());
  for (int sig : signals->inherited_ignored()) {
    log.post((signal_name(sig) + ": ignored, as it was when the daemon started (nohup?)").c_str());
  }

  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto watchdog = watchdog_interval();
  auto last_ping = started;
  auto all = std::make_unique<LatencyHistogram::Snapshot>();
  char line[Pipeline::kLineBytes];
  int exit_status = 0;
  for (;;) {
    pid_t from = 0;
    const int sig = signals->wait(std::chrono::milliseconds(50), &from);
    const SignalAction action = sig > 0 ? daemon_signal_action(sig) : SignalAction::kDefault;
    if (action == SignalAction::kReportStats) {
      describe_since_start(**pipeline, started, *all, line);
      log.post((signal_name(sig) + ": " + line).c_str());
    } else if (action == SignalAction::kStop || action == SignalAction::kStopUnexpected) {
      exit_status = stop_exit_status(sig);
      std::string why = signal_name(sig) + ": stopping" + sender_of(from);
      if (exit_status != 0)
        why += "; not a stop request: exit status " + std::to_string(exit_status);
      log.post(why.c_str());
      break;
    }
    if ((*pipeline)->finished()) {
      log.post("the camera stream ended: stopping");
      break;
    }
    // A pipeline that sends no scans any more must not keep the watchdog quiet.
    if (watchdog.count() > 0 && Clock::now() - last_ping >= watchdog && (*pipeline)->alive()) {
      notify_watchdog();
      last_ping = Clock::now();
    }
  }
  notify_stopping();
  if (web) web->stop();
  const Status stopped = (*pipeline)->stop();
  describe_since_start(**pipeline, started, *all, line);
  log.post((std::string("total ") + line).c_str());
  if (!stopped.is_ok()) log.post(stopped.to_string().c_str());  // as fail() writes it
  log.close(kLogPatience);
  return stopped.is_ok() ? exit_status : 1;
}

}  // namespace panonav::app
