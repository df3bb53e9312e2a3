#include "planner/thread_pool.h"

#include <stdexcept>
#include <string>

namespace sigmaplan {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("threads must be >= 1, got " + std::to_string(threads));
  }
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::RunTasks() {
  // Called with mutex_ held; takes tasks until none is left.
  std::unique_lock<std::mutex> lock(mutex_, std::adopt_lock);
  while (next_ < count_) {
    const int i = next_++;
    ++running_;
    lock.unlock();
    invoke_(task_, i);
    lock.lock();
    --running_;
  }
  if (running_ == 0) done_.notify_all();
  lock.release();  // the caller keeps holding mutex_
}

void ThreadPool::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  long seen = generation_;
  while (true) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    lock.release();
    RunTasks();
    lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  }
}

void ThreadPool::Run(int count, Invoke invoke, const void* task) {
  if (workers_.empty() || count <= 1) {
    for (int i = 0; i < count; ++i) invoke(task, i);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  invoke_ = invoke;
  task_ = task;
  count_ = count;
  next_ = 0;
  ++generation_;
  wake_.notify_all();
  lock.release();
  RunTasks();
  lock = std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  done_.wait(lock, [&] { return next_ >= count_ && running_ == 0; });
  invoke_ = nullptr;
  task_ = nullptr;
  count_ = 0;
}

}  // namespace sigmaplan
