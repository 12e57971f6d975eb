// SPDX-License-Identifier: Apache-2.0
// The newest-wins hand-over: the reader always gets the latest value, overwritten values are
// counted, the three buffers never alias between writer and reader, and a waiting reader wakes.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "app/newest_slot.hpp"

namespace panonav::app {
namespace {

TEST(NewestSlot, ReaderGetsTheNewestAndOverwritesAreCounted) {
  NewestSlot slot;
  std::array<int, NewestSlot::kBuffers> buf{};
  EXPECT_FALSE(slot.take());
  buf[static_cast<std::size_t>(slot.write_index())] = 1;
  slot.publish();
  buf[static_cast<std::size_t>(slot.write_index())] = 2;
  slot.publish();  // 1 was never taken
  ASSERT_TRUE(slot.take());
  EXPECT_EQ(buf[static_cast<std::size_t>(slot.read_index())], 2);
  EXPECT_EQ(slot.overwritten(), 1u);
  EXPECT_FALSE(slot.take());  // nothing newer
  buf[static_cast<std::size_t>(slot.write_index())] = 3;
  slot.publish();
  ASSERT_TRUE(slot.take());
  EXPECT_EQ(buf[static_cast<std::size_t>(slot.read_index())], 3);
  EXPECT_EQ(slot.overwritten(), 1u);
}

TEST(NewestSlot, WriterNeverWritesWhatTheReaderHolds) {
  NewestSlot slot;
  for (int i = 0; i < 50; ++i) {
    slot.publish();
    if (i % 3 == 0) {
      ASSERT_TRUE(slot.take());
    }
    ASSERT_NE(slot.write_index(), slot.read_index());
  }
}

TEST(NewestSlot, ConcurrentValuesOnlyIncreaseAndTheLastArrives) {
  NewestSlot slot;
  std::array<std::atomic<int>, NewestSlot::kBuffers> buf{};
  constexpr int kValues = 200000;
  std::thread writer([&] {
    for (int v = 1; v <= kValues; ++v) {
      buf[static_cast<std::size_t>(slot.write_index())].store(v, std::memory_order_relaxed);
      slot.publish();
    }
  });
  int last = 0;
  while (last < kValues) {
    const std::uint32_t seen = slot.wake_count();
    if (slot.take()) {
      const int v = buf[static_cast<std::size_t>(slot.read_index())].load();
      ASSERT_GT(v, last);
      last = v;
      continue;
    }
    slot.wait(seen);
  }
  writer.join();
  EXPECT_EQ(last, kValues);
}

TEST(NewestSlot, WakeReleasesAWaitingReader) {
  NewestSlot slot;
  std::atomic<bool> woke{false};
  const std::uint32_t seen = slot.wake_count();
  std::thread reader([&] {
    slot.wait(seen);
    woke = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(woke.load());
  slot.wake();
  reader.join();
  EXPECT_TRUE(woke.load());
  EXPECT_FALSE(slot.take());  // a wake is not a value
}

}  // namespace
}  // namespace panonav::app
