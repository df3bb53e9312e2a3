// A reader's own delivery thread (Qos::delivery == Delivery::kOwnThread):
// the backend's listener only wakes it, and it takes, converts and hands on
// the reader's samples, so a large or slow sample on that topic holds up no
// other topic's callbacks on the backend's receive thread.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace sigmaplan::transport {

class DeliveryThread {
 public:
  /// Starts the thread; `drain` takes and delivers whatever the reader has.
  explicit DeliveryThread(std::function<void()> drain);
  ~DeliveryThread();  ///< Stop()
  DeliveryThread(const DeliveryThread&) = delete;
  DeliveryThread& operator=(const DeliveryThread&) = delete;

  /// From the backend's listener: `drain` runs once more after this call
  /// (notifications while it waits or runs coalesce into one run).
  void Notify();

  /// Ends the thread after the drain in progress, if any; later
  /// notifications do nothing. The reader's owner calls this before it
  /// deletes the reader the drain takes from.
  void Stop();

 private:
  void Run();

  std::function<void()> drain_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_{false};  ///< guarded by mutex_
  bool stop_{false};     ///< guarded by mutex_
  std::thread thread_;
};

}  // namespace sigmaplan::transport
