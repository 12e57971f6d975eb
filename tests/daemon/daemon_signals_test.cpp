// SPDX-License-Identifier: Apache-2.0
// The daemon's signal table against signal(7), written out here independently: every signal
// whose default action ends the process has an action, except the synchronous faults that
// cannot be handled meaningfully (and SIGKILL, which cannot be handled at all); signals whose
// default is to be ignored or to stop the process are left alone, SIGTTOU aside.
#include <gtest/gtest.h>

#include <signal.h>

#include <set>
#include <string>

#include "app/daemon_signals.hpp"

namespace panonav::app {
namespace {

// signal(7), "Standard signals": default action Term or Core.
std::set<int> terminating() {
  std::set<int> s = {SIGHUP,  SIGINT,  SIGQUIT, SIGILL,    SIGTRAP, SIGABRT, SIGBUS,
                     SIGFPE,  SIGKILL, SIGUSR1, SIGSEGV,   SIGUSR2, SIGPIPE, SIGALRM,
                     SIGTERM, SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF, SIGIO,   SIGSYS};
#ifdef SIGSTKFLT
  s.insert(SIGSTKFLT);
#endif
#ifdef SIGPWR
  s.insert(SIGPWR);
#endif
  // Real-time signals: Term by default.
  for (int sig = SIGRTMIN; sig <= SIGRTMAX; ++sig) s.insert(sig);
  return s;
}

const std::set<int> kSynchronous = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS};

TEST(DaemonSignals, EveryTerminatingSignalHasAnAction) {
  for (int sig : terminating()) {
    if (sig == SIGKILL || kSynchronous.count(sig) != 0) {
      EXPECT_EQ(daemon_signal_action(sig), SignalAction::kDefault) << signal_name(sig);
    } else {
      EXPECT_NE(daemon_signal_action(sig), SignalAction::kDefault) << signal_name(sig);
    }
  }
}

TEST(DaemonSignals, TheDocumentedActions) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    EXPECT_EQ(daemon_signal_action(sig), SignalAction::kStop) << signal_name(sig);
    EXPECT_EQ(stop_exit_status(sig), 0);
  }
  EXPECT_EQ(daemon_signal_action(SIGPIPE), SignalAction::kIgnore);
  EXPECT_EQ(daemon_signal_action(SIGTTOU), SignalAction::kIgnore);
  EXPECT_EQ(daemon_signal_action(SIGUSR1), SignalAction::kReportStats);
  for (int sig : {SIGQUIT, SIGALRM, SIGUSR2, SIGXCPU, SIGRTMIN, SIGRTMAX}) {
    EXPECT_EQ(daemon_signal_action(sig), SignalAction::kStopUnexpected) << signal_name(sig);
    EXPECT_EQ(stop_exit_status(sig), 128 + sig);
  }
  // Not ending the process by default: left alone.
  for (int sig : {SIGCHLD, SIGCONT, SIGURG, SIGWINCH, SIGTSTP, SIGTTIN, SIGSTOP}) {
    EXPECT_EQ(daemon_signal_action(sig), SignalAction::kDefault) << signal_name(sig);
  }
  EXPECT_EQ(daemon_signal_action(0), SignalAction::kDefault);
  EXPECT_EQ(daemon_signal_action(SIGRTMAX + 1), SignalAction::kDefault);
}

TEST(DaemonSignals, NamesAsKillListsThem) {
  EXPECT_EQ(signal_name(SIGHUP), "SIGHUP");
  EXPECT_EQ(signal_name(SIGIO), "SIGIO");
  EXPECT_EQ(signal_name(SIGRTMIN), "SIGRTMIN");
  EXPECT_EQ(signal_name(SIGRTMIN + 3), "SIGRTMIN+3");
  EXPECT_EQ(signal_name(SIGRTMAX), "SIGRTMAX");
  EXPECT_EQ(signal_name(SIGRTMAX - 1), "SIGRTMAX-1");
  EXPECT_EQ(signal_name(0), "signal 0");
}

}  // namespace
}  // namespace panonav::app
