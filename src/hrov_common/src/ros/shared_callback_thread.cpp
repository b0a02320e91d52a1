#include "hrov_common/ros/shared_callback_thread.h"

#include <mutex>

namespace hrov {

std::shared_ptr<SharedCallbackThread> SharedCallbackThread::acquire() {
  static std::mutex mutex;
  static std::weak_ptr<SharedCallbackThread> current;
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<SharedCallbackThread> t = current.lock();
  if (!t) {
    t.reset(new SharedCallbackThread());
    current = t;
  }
  return t;
}

SharedCallbackThread::SharedCallbackThread() : state_(std::make_shared<State>()) {
  thread_ = std::thread([s = state_] {
    // callAvailable runs what is queued now; what those callbacks publish to nodelets of this
    // thread is run by the next call, without waiting. 0.1 s bounds the wait for a stop.
    while (s->running) s->queue.callAvailable(ros::WallDuration(0.1));
  });
}

SharedCallbackThread::~SharedCallbackThread() {
  state_->running = false;
  state_->queue.disable();  // wakes the thread if it waits for a callback
  if (thread_.get_id() == std::this_thread::get_id())
    thread_.detach();  // released by one of its own callbacks: the loop ends after it
  else
    thread_.join();
}

}  // namespace hrov
