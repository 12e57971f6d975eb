// SPDX-License-Identifier: Apache-2.0
#include "app/daemon_signals.hpp"

#include <pthread.h>

#include <cerrno>
#include <cstring>

namespace panonav::app {
namespace {

struct Rule {
  int signo;
  const char* name;
  SignalAction action;
};

// The one list. The real-time signals (SIGRTMIN..SIGRTMAX, whose numbers glibc decides at run
// time) are kStopUnexpected too, in daemon_signal_action().
const Rule kRules[] = {
    // A request to stop: systemd's KillSignal, ^C, a closed terminal or session. A reload on
    // SIGHUP would have to swap model, camera and bus under a running pipeline: not done.
    {SIGTERM, "SIGTERM", SignalAction::kStop},
    {SIGINT, "SIGINT", SignalAction::kStop},
    {SIGHUP, "SIGHUP", SignalAction::kStop},
    {SIGUSR1, "SIGUSR1", SignalAction::kReportStats},
    // A log reader that went away must not end the daemon: writes fail with EPIPE instead.
    {SIGPIPE, "SIGPIPE", SignalAction::kIgnore},
    // With `stty tostop` a background daemon's first log line would stop the whole process,
    // the control loop with it; ignored, the line is written.
    {SIGTTOU, "SIGTTOU", SignalAction::kIgnore},
    // Nothing sends these to the daemon by design (^\, timers and profilers it does not use,
    // resource limits, power failure): whoever did, the robot still gets the STOP scan, and the
    // exit status says it was not a requested stop.
    {SIGQUIT, "SIGQUIT", SignalAction::kStopUnexpected},
    {SIGUSR2, "SIGUSR2", SignalAction::kStopUnexpected},
    {SIGALRM, "SIGALRM", SignalAction::kStopUnexpected},
    {SIGVTALRM, "SIGVTALRM", SignalAction::kStopUnexpected},
    {SIGPROF, "SIGPROF", SignalAction::kStopUnexpected},
    {SIGIO, "SIGIO", SignalAction::kStopUnexpected},  // = SIGPOLL
    {SIGXCPU, "SIGXCPU", SignalAction::kStopUnexpected},
    // Sent by kill. A write past RLIMIT_FSIZE raises it in the writing thread, which has it
    // blocked, so that write fails with EFBIG and is handled as a failed send instead.
    {SIGXFSZ, "SIGXFSZ", SignalAction::kStopUnexpected},
#ifdef SIGPWR
    {SIGPWR, "SIGPWR", SignalAction::kStopUnexpected},
#endif
#ifdef SIGSTKFLT
    {SIGSTKFLT, "SIGSTKFLT", SignalAction::kStopUnexpected},
#endif
    // Left to the system (daemon_signals.hpp says why); listed for their names.
    {SIGSEGV, "SIGSEGV", SignalAction::kDefault},
    {SIGBUS, "SIGBUS", SignalAction::kDefault},
    {SIGFPE, "SIGFPE", SignalAction::kDefault},
    {SIGILL, "SIGILL", SignalAction::kDefault},
    {SIGABRT, "SIGABRT", SignalAction::kDefault},
    {SIGTRAP, "SIGTRAP", SignalAction::kDefault},
    {SIGSYS, "SIGSYS", SignalAction::kDefault},
    {SIGKILL, "SIGKILL", SignalAction::kDefault},
    {SIGSTOP, "SIGSTOP", SignalAction::kDefault},
    {SIGTSTP, "SIGTSTP", SignalAction::kDefault},
    {SIGTTIN, "SIGTTIN", SignalAction::kDefault},
    {SIGCHLD, "SIGCHLD", SignalAction::kDefault},
    {SIGCONT, "SIGCONT", SignalAction::kDefault},
    {SIGURG, "SIGURG", SignalAction::kDefault},
    {SIGWINCH, "SIGWINCH", SignalAction::kDefault},
};

const Rule* rule_of(int signo) {
  for (const Rule& r : kRules) {
    if (r.signo == signo) return &r;
  }
  return nullptr;
}

bool is_realtime(int signo) {
  return signo >= SIGRTMIN && signo <= SIGRTMAX;
}

}  // namespace

SignalAction daemon_signal_action(int signo) {
  if (const Rule* r = rule_of(signo)) return r->action;
  return is_realtime(signo) ? SignalAction::kStopUnexpected : SignalAction::kDefault;
}

int stop_exit_status(int signo) {
  return daemon_signal_action(signo) == SignalAction::kStopUnexpected ? 128 + signo : 0;
}

std::string signal_name(int signo) {
  if (const Rule* r = rule_of(signo)) return r->name;
  if (is_realtime(signo)) {
    // kill -l counts the lower half up from SIGRTMIN and the upper half down from SIGRTMAX.
    const int up = signo - SIGRTMIN;
    const int down = SIGRTMAX - signo;
    if (up == 0) return "SIGRTMIN";
    if (down == 0) return "SIGRTMAX";
    return up <= (SIGRTMAX - SIGRTMIN) / 2 ? "SIGRTMIN+" + std::to_string(up)
                                           : "SIGRTMAX-" + std::to_string(down);
  }
  return "signal " + std::to_string(signo);
}

Result<DaemonSignals> DaemonSignals::install() {
  DaemonSignals d;
  sigemptyset(&d.waited_);
  for (int signo = 1; signo <= SIGRTMAX; ++signo) {
    const SignalAction action = daemon_signal_action(signo);
    if (action == SignalAction::kDefault) continue;
    struct sigaction old {};
    if (sigaction(signo, nullptr, &old) != 0) {
      return internal_error("cannot read the disposition of " + signal_name(signo) + ": " +
                            std::strerror(errno));
    }
    const bool ignored = (old.sa_flags & SA_SIGINFO) == 0 && old.sa_handler == SIG_IGN;
    if (action == SignalAction::kIgnore) {
      struct sigaction ign {};
      ign.sa_handler = SIG_IGN;
      sigemptyset(&ign.sa_mask);
      if (sigaction(signo, &ign, nullptr) != 0) {
        return internal_error("cannot ignore " + signal_name(signo) + ": " + std::strerror(errno));
      }
      continue;
    }
    if (ignored && signo != SIGTERM) {
      d.inherited_ignored_.push_back(signo);
      continue;
    }
    sigaddset(&d.waited_, signo);
  }
  if (const int err = pthread_sigmask(SIG_BLOCK, &d.waited_, nullptr); err != 0) {
    return internal_error(std::string("cannot block the daemon's signals: ") + std::strerror(err));
  }
  return d;
}

int DaemonSignals::wait(std::chrono::milliseconds timeout, pid_t* from_pid) const {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  siginfo_t info{};
  const int signo = sigtimedwait(&waited_, &info, &ts);
  if (signo <= 0) return 0;  // timeout (EAGAIN) or EINTR
  // si_code <= 0: sent by a process (SI_USER, SI_QUEUE, SI_TKILL), si_pid is the sender.
  if (from_pid != nullptr) *from_pid = info.si_code <= 0 ? info.si_pid : 0;
  return signo;
}

}  // namespace panonav::app
