// A fixed set of worker threads that run one parallel-for at a time. Created
// once (no thread creation per MPPI iteration); the calling thread works too.
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace sigmaplan {

class ThreadPool {
 public:
  /// `threads` >= 1 in all, counting the caller: threads - 1 workers start.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls task(i) for i in [0, count), spread over the threads; returns when
  /// all are done. Not reentrant: one ParallelFor at a time. Allocates
  /// nothing (the task is passed by reference, not as a std::function).
  template <class Task>
  void ParallelFor(int count, const Task& task) {
    Run(
        count, [](const void* t, int i) { (*static_cast<const Task*>(t))(i); }, &task);
  }

 private:
  using Invoke = void (*)(const void* task, int i);
  void Run(int count, Invoke invoke, const void* task);
  void WorkerLoop();
  void RunTasks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  Invoke invoke_{nullptr};
  const void* task_{nullptr};
  int count_{0};
  int next_{0};
  int running_{0};
  long generation_{0};
  bool stop_{false};
};

}  // namespace sigmaplan
