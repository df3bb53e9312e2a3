#include "services/transport/delivery_thread.h"

#include <utility>

namespace sigmaplan::transport {

DeliveryThread::DeliveryThread(std::function<void()> drain)
    : drain_(std::move(drain)), thread_([this] { Run(); }) {}

DeliveryThread::~DeliveryThread() { Stop(); }

void DeliveryThread::Notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    pending_ = true;
  }
  wake_.notify_one();
}

void DeliveryThread::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void DeliveryThread::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return pending_ || stop_; });
    if (stop_) return;
    pending_ = false;
    lock.unlock();
    drain_();
    lock.lock();
  }
}

}  // namespace sigmaplan::transport
