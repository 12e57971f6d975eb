// SPDX-License-Identifier: Apache-2.0
// A fixed pool of worker threads created once at start-up. parallel_for hands out task indices
// dynamically; callers make each task write disjoint outputs in a fixed order, so results are
// bit-identical for any thread count. No allocation after construction.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace panonav {

// A non-owning reference to a callable `void(int task, int worker)`.
class TaskRef {
 public:
  template <typename F>
  TaskRef(F& f)  // NOLINT(google-explicit-constructor)
      : obj_(static_cast<void*>(&f)), call_([](void* o, int t, int w) { (*static_cast<F*>(o))(t, w); }) {}
  void operator()(int task, int worker) const { call_(obj_, task, worker); }

 private:
  void* obj_;
  void (*call_)(void*, int, int);
};

class ThreadPool {
 public:
  // `threads` >= 1 counts the calling thread: threads - 1 workers are started.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  // Runs fn(task, worker) for task in [0, n_tasks), worker in [0, threads()). Returns when all
  // tasks are done. Not re-entrant: call it from one thread at a time.
  void parallel_for(int n_tasks, TaskRef fn);

  template <typename F>
  void run(int n_tasks, F&& f) {
    std::remove_reference_t<F>& ref = f;
    parallel_for(n_tasks, TaskRef(ref));
  }

 private:
  void worker_main(int worker);
  void drain(int worker);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // guarded by mu_
  bool stop_ = false;             // guarded by mu_
  int busy_ = 0;                  // workers still inside the current generation, guarded by mu_
  const TaskRef* fn_ = nullptr;
  int n_tasks_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace panonav
