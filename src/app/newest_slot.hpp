// SPDX-License-Identifier: Apache-2.0
// The one-slot, newest-wins hand-over between two threads (a triple buffer): the writer fills
// its own buffer and publishes it, which swaps it with the middle one; the reader takes the
// middle one when it is fresh. A newer value overwrites one the reader has not taken yet (and
// that is counted), so the reader always gets the newest and nothing ever queues up behind it.
// Neither side blocks the other: publish() and take() are one atomic exchange each. The reader
// waits for news on a futex (std::atomic::wait), which wake() also releases, e.g. to stop.
//
// The buffers themselves live with the caller, indexed 0..2: the writer writes buffer
// write_index(), the reader reads buffer read_index() after a successful take().
#pragma once

#include <atomic>
#include <cstdint>

namespace panonav::app {

class NewestSlot {
 public:
  static constexpr int kBuffers = 3;

  int write_index() const { return back_; }
  int read_index() const { return front_; }

  // Writer: hands buffer write_index() over; the writer continues with another buffer.
  void publish() {
    const std::uint32_t old =
        middle_.exchange(static_cast<std::uint32_t>(back_) | kFresh, std::memory_order_acq_rel);
    back_ = static_cast<int>(old & kIndexMask);
    if ((old & kFresh) != 0) overwritten_.fetch_add(1, std::memory_order_relaxed);
    wake();
  }

  // Reader: true when a value newer than the last one taken was published; it is then in
  // buffer read_index() until the next take().
  bool take() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint32_t old =
        middle_.exchange(static_cast<std::uint32_t>(front_), std::memory_order_acq_rel);
    front_ = static_cast<int>(old & kIndexMask);
    return true;
  }

  // Reader: the wake count to pass to wait(); read it before checking take().
  std::uint32_t wake_count() const { return wakes_.load(std::memory_order_acquire); }
  // Reader: sleeps until a publish() or wake() after `seen` = wake_count() (returns at once if
  // one already happened).
  void wait(std::uint32_t seen) const { wakes_.wait(seen, std::memory_order_acquire); }
  // Anyone: releases a waiting reader (publish() does this itself).
  void wake() {
    wakes_.fetch_add(1, std::memory_order_release);
    wakes_.notify_all();
  }

  // Values published over one the reader had not taken yet.
  std::uint64_t overwritten() const { return overwritten_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kIndexMask = 3;
  static constexpr std::uint32_t kFresh = 4;

  int back_ = 0;   // the writer's
  int front_ = 1;  // the reader's
  std::atomic<std::uint32_t> middle_{2};
  std::atomic<std::uint32_t> wakes_{0};
  std::atomic<std::uint64_t> overwritten_{0};
};

}  // namespace panonav::app
