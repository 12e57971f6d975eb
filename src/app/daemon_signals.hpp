// SPDX-License-Identifier: Apache-2.0
// What `panonav run` does with each signal, in one table (daemon_signals.cpp): every signal
// whose default action would end the process (signal(7)) is either taken by the main thread
// (sigtimedwait), so that the daemon stops with the STOP scan as its last frame, or ignored.
//
// Not handled, on purpose: SIGKILL and SIGSTOP cannot be; the synchronous faults SIGSEGV,
// SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP and SIGSYS come from a thread that cannot go on, so
// the process dies as the system decides (a core dump) without the STOP scan. The motor
// controller then stops the robot on its own: no heartbeat within its status timeout and no
// scan within its scan timeout both mean no free space (docs/PROTOCOL.md, "Receiving rules").
// SIGTSTP, SIGTTIN and the signals ignored by default are left as they are.
#pragma once

#include <signal.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::app {

enum class SignalAction : std::uint8_t {
  kDefault,         // left to the system (see above)
  kStop,            // stop cleanly, exit status 0: SIGTERM, SIGINT, SIGHUP
  kStopUnexpected,  // stop cleanly, exit status 128 + the signal's number
  kReportStats,     // SIGUSR1: the statistics since start on stderr now, then carry on
  kIgnore,          // SIGPIPE (a closed log reader is an EPIPE), SIGTTOU (tostop terminals)
};

SignalAction daemon_signal_action(int signo);
// 0 for kStop, 128 + signo for kStopUnexpected (what a shell reports for a death by that
// signal, so a supervisor's Restart=on-failure restarts the daemon).
int stop_exit_status(int signo);
// "SIGHUP", "SIGRTMIN+3", "SIGRTMAX-1" as kill -l writes them; "signal N" for others.
std::string signal_name(int signo);

// The daemon's signals, installed in the calling thread before any other thread exists so that
// every thread inherits the mask and none is interrupted in a camera or CAN call.
class DaemonSignals {
 public:
  // kIgnore signals get SIG_IGN; the others with an action are blocked and waited for, except
  // those ignored when the daemon started (nohup; a script's background job), which stay
  // ignored as the parent asked; SIGTERM, a supervisor's stop, is taken whatever it inherited.
  static Result<DaemonSignals> install();

  // The next signal, waiting at most `timeout`; 0 when none came. `from_pid` gets the sender
  // when a process sent it (kill, sigqueue), else 0 (the kernel, e.g. SIGXCPU).
  int wait(std::chrono::milliseconds timeout, pid_t* from_pid) const;

  // The signals kept ignored because they were ignored on entry.
  const std::vector<int>& inherited_ignored() const { return inherited_ignored_; }

 private:
  sigset_t waited_{};
  std::vector<int> inherited_ignored_;
};

}  // namespace panonav::app
