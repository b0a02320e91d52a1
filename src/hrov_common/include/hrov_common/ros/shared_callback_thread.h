// One callback thread for several nodelets of a manager (issue 18: under_ice at 25x).
//
// The nodelet manager hands every message to another nodelet through two thread wake-ups (its
// dispatch thread, then a worker thread). In lockstep a control tick is a chain of such hand-
// offs (/clock -> sensors -> navigation -> control -> thruster command -> acknowledgements),
// and on two cores the wake-ups, not the work, were most of a tick's wall time. Nodelets put
// on this thread (hrov_common/OnSharedThread) share one ros::CallbackQueue served by one thread:
// a message one of them publishes to another is queued and run next by the same thread, with
// no wake-up. Callbacks run one at a time in the order they were queued, so no nodelet sees
// more concurrency than on its own single-threaded queue of the manager.
//
// A callback on this thread must not wait for another callback of this thread (it would wait
// forever): none of the stack's nodelets does; they keep state between callbacks.
#pragma once

#include <ros/callback_queue.h>

#include <atomic>
#include <memory>
#include <thread>

namespace hrov {

class SharedCallbackThread {
 public:
  // The process's thread, started by the first call; it stops (and is joined) when the last
  // holder releases it.
  static std::shared_ptr<SharedCallbackThread> acquire();

  ros::CallbackQueue* queue() { return &state_->queue; }
  // The serving thread's id (for tests).
  std::thread::id threadId() const { return thread_.get_id(); }

  ~SharedCallbackThread();
  SharedCallbackThread(const SharedCallbackThread&) = delete;
  SharedCallbackThread& operator=(const SharedCallbackThread&) = delete;

 private:
  SharedCallbackThread();
  // Shared by the object and its thread, so that a release from the thread itself (detached
  // then) leaves the thread a queue to finish on.
  struct State {
    ros::CallbackQueue queue;
    std::atomic<bool> running{true};
  };
  std::shared_ptr<State> state_;
  std::thread thread_;
};

}  // namespace hrov
