// DeliveryThread without DDS: a notification runs the drain on the thread,
// notifications while it runs coalesce into one more run, Stop ends it and
// later notifications do nothing.
#include "services/transport/delivery_thread.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace sigmaplan::transport {
namespace {

constexpr auto kWait = std::chrono::seconds(10);  // bound of every wait (never reached)

struct Drains {
  std::mutex mutex;
  std::condition_variable cv;
  int runs = 0;
  bool release = true;  ///< a drain returns only while this is true
  std::thread::id thread;
};

TEST(DeliveryThread, NotificationsRunTheDrainOnItsThreadAndCoalesce) {
  Drains d;
  DeliveryThread delivery([&] {
    std::unique_lock<std::mutex> lock(d.mutex);
    ++d.runs;
    d.thread = std::this_thread::get_id();
    d.cv.notify_all();
    d.cv.wait_for(lock, kWait, [&] { return d.release; });
  });
  std::unique_lock<std::mutex> lock(d.mutex);
  d.release = false;
  lock.unlock();
  delivery.Notify();
  lock.lock();
  ASSERT_TRUE(d.cv.wait_for(lock, kWait, [&] { return d.runs == 1; }));
  EXPECT_NE(d.thread, std::this_thread::get_id());
  lock.unlock();
  // While the first drain runs: three notifications, one more drain.
  for (int i = 0; i < 3; ++i) delivery.Notify();
  lock.lock();
  d.release = true;
  d.cv.notify_all();
  ASSERT_TRUE(d.cv.wait_for(lock, kWait, [&] { return d.runs == 2; }));
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // no third one comes
  lock.lock();
  EXPECT_EQ(d.runs, 2);
}

TEST(DeliveryThread, StopEndsItAndLaterNotificationsDoNothing) {
  Drains d;
  DeliveryThread delivery([&] {
    std::lock_guard<std::mutex> lock(d.mutex);
    ++d.runs;
  });
  delivery.Stop();
  delivery.Notify();
  delivery.Stop();  // twice: no effect
  std::lock_guard<std::mutex> lock(d.mutex);
  EXPECT_EQ(d.runs, 0);
}

}  // namespace
}  // namespace sigmaplan::transport
