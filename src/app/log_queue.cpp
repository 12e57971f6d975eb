// SPDX-License-Identifier: Apache-2.0
#include "app/log_queue.hpp"

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace panonav::app {
namespace {

// How often a writer waiting for the stream looks whether close() gave up on it.
constexpr int kPollMs = 50;

}  // namespace

LogQueue::State::State(int fd_in, const char* prefix_in) : fd(fd_in), prefix(prefix_in) {
  // The prefix leaves room for some of the line and its newline.
  if (prefix.size() > kLineBytes / 2) prefix.resize(kLineBytes / 2);
}

LogQueue::LogQueue(int fd, const char* prefix) : state_(std::make_shared<State>(fd, prefix)) {}

LogQueue::~LogQueue() {
  close(std::chrono::milliseconds(200));
}

Status LogQueue::start() {
  if (thread_.joinable()) return failed_precondition("log: started twice");
  try {
    thread_ = std::thread(run, state_);
  } catch (const std::system_error& e) {
    return resource_exhausted(std::string("log: cannot start its thread: ") + e.what());
  }
  return Status::ok();
}

void LogQueue::post(const char* line) {
  State& s = *state_;
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.closing) return;
  if (s.count == kLines) {
    s.dropped.fetch_add(1, std::memory_order_relaxed);
    ++s.dropped_after[(s.head + s.count - 1) % kLines];
    return;
  }
  const std::size_t slot = (s.head + s.count) % kLines;
  s.dropped_after[slot] = 0;
  char* out = s.lines[slot].data();
  const std::size_t room = kLineBytes - s.prefix.size() - 1;
  const std::size_t n = strnlen(line, room);
  std::memcpy(out, s.prefix.data(), s.prefix.size());
  std::memcpy(out + s.prefix.size(), line, n);
  out[s.prefix.size() + n] = '\n';
  s.sizes[slot] = s.prefix.size() + n + 1;
  ++s.count;
  s.changed.notify_all();
}

bool LogQueue::close(std::chrono::milliseconds patience) {
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  s.closing = true;
  s.changed.notify_all();
  if (!thread_.joinable()) return s.count == 0;
  bool drained = s.changed.wait_for(lock, patience, [&] { return s.finished; });
  if (!drained) {
    s.abandon.store(true);
    s.changed.notify_all();
    // A writer in poll() sees `abandon` within kPollMs; one inside write(2) may never return.
    s.changed.wait_for(lock, std::chrono::milliseconds(4 * kPollMs), [&] { return s.finished; });
  }
  const bool finished = s.finished;
  lock.unlock();
  if (finished) {
    thread_.join();
  } else {
    thread_.detach();  // it holds its own reference to the state
  }
  return drained;
}

std::uint64_t LogQueue::dropped() const {
  return state_->dropped.load(std::memory_order_relaxed);
}

std::uint64_t LogQueue::failed_writes() const {
  return state_->failed.load(std::memory_order_relaxed);
}

bool LogQueue::write_all(State& s, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    if (s.abandon.load()) return false;
    // Waiting in poll() rather than in write(2) keeps the writer able to give up at close().
    pollfd p{s.fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, kPollMs);
    if (ready == 0 || (ready < 0 && errno == EINTR)) continue;
    if (ready < 0) return false;
    const ssize_t n = ::write(s.fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return false;  // EPIPE, EIO, EBADF, ENOSPC: this line is lost, the next may fare better
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void LogQueue::run(const std::shared_ptr<State>& state) {
  State& s = *state;
  // A write to a pipe whose reader is gone must be an EPIPE here, never a SIGPIPE that ends
  // the process, whatever disposition the process has.
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);

  std::array<char, kLineBytes> line{};
  std::array<char, kLineBytes> note{};
  for (;;) {
    std::size_t size = 0;
    std::size_t note_size = 0;
    {
      std::unique_lock<std::mutex> lock(s.mutex);
      s.changed.wait(lock, [&] { return s.count > 0 || s.closing; });
      if (s.count == 0 || s.abandon.load()) break;
      size = s.sizes[s.head];
      std::memcpy(line.data(), s.lines[s.head].data(), size);
      if (const std::uint64_t gap = s.dropped_after[s.head]; gap > 0) {
        const int k =
            std::snprintf(note.data(), note.size(),
                          "%s(%" PRIu64 " log lines dropped: the log stream was not taking them)\n",
                          s.prefix.c_str(), gap);
        note_size = k > 0 ? std::min(static_cast<std::size_t>(k), note.size() - 1) : 0;
      }
      s.head = (s.head + 1) % kLines;
      --s.count;
    }
    if (!write_all(s, line.data(), size)) s.failed.fetch_add(1);
    if (note_size > 0 && !write_all(s, note.data(), note_size)) s.failed.fetch_add(1);
  }
  std::lock_guard<std::mutex> lock(s.mutex);
  s.finished = true;
  s.changed.notify_all();
}

}  // namespace panonav::app
