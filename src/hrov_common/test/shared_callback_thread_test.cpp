// hrov::SharedCallbackThread and hrov_common/OnSharedThread (issue 18: the lockstep chain on one
// callback thread).
#include "hrov_common/ros/shared_callback_thread.h"

#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace {

// A callback that records its number and the thread it ran on, and may queue a follower.
struct Recorder {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<int> order;
  std::vector<std::thread::id> threads;
  void add(int i) {
    std::lock_guard<std::mutex> lk(mu);
    order.push_back(i);
    threads.push_back(std::this_thread::get_id());
    cv.notify_all();
  }
  bool waitFor(size_t n) {
    std::unique_lock<std::mutex> lk(mu);
    return cv.wait_for(lk, std::chrono::seconds(5), [&] { return order.size() >= n; });
  }
};

class Call : public ros::CallbackInterface {
 public:
  Call(Recorder* r, int i, ros::CallbackQueue* then = nullptr, int then_i = 0)
      : r_(r), i_(i), then_(then), then_i_(then_i) {}
  CallResult call() override {
    r_->add(i_);
    if (then_) then_->addCallback(boost::make_shared<Call>(r_, then_i_));
    return Success;
  }

 private:
  Recorder* r_;
  int i_;
  ros::CallbackQueue* then_;
  int then_i_;
};

TEST(SharedCallbackThread, OneThreadWhileHeldANewOneAfterRelease) {
  auto a = hrov::SharedCallbackThread::acquire();
  auto b = hrov::SharedCallbackThread::acquire();
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(a->queue(), b->queue());
  EXPECT_NE(a->threadId(), std::thread::id());
  std::weak_ptr<hrov::SharedCallbackThread> seen = a;
  a.reset();
  EXPECT_FALSE(seen.expired());  // still held by b
  b.reset();                     // the last holder: destroyed, its thread joined
  EXPECT_TRUE(seen.expired());
  auto c = hrov::SharedCallbackThread::acquire();  // a new one on demand
  EXPECT_NE(c->threadId(), std::thread::id());
}

TEST(SharedCallbackThread, RunsCallbacksInQueueOrderOnItsThread) {
  auto t = hrov::SharedCallbackThread::acquire();
  Recorder r;
  // 1 queues 4 while it runs (a message one nodelet publishes to another): 4 runs after 2, 3,
  // on the same thread, without another wake-up being needed.
  t->queue()->addCallback(boost::make_shared<Call>(&r, 1, t->queue(), 4));
  t->queue()->addCallback(boost::make_shared<Call>(&r, 2));
  t->queue()->addCallback(boost::make_shared<Call>(&r, 3));
  ASSERT_TRUE(r.waitFor(4));
  EXPECT_EQ(r.order, (std::vector<int>{1, 2, 3, 4}));
  for (const auto& id : r.threads) EXPECT_EQ(id, t->threadId());
  EXPECT_NE(t->threadId(), std::this_thread::get_id());
}

TEST(SharedCallbackThread, ReleaseStopsTheThreadPromptly) {
  auto t = hrov::SharedCallbackThread::acquire();
  const auto w0 = std::chrono::steady_clock::now();
  t.reset();  // the thread waits in callAvailable (0.1 s at most): disable() wakes it
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  EXPECT_LT(s, 1.0);
}

// The nodelet: refused, with nothing loaded, when its arguments do not name a loadable type.
TEST(OnSharedThread, RefusesMissingOrUnknownOrItsOwnType) {
  nodelet::Loader loader(false);
  const nodelet::M_string remap;
  EXPECT_FALSE(loader.load("/a", "hrov_common/OnSharedThread", remap, {}));
  EXPECT_FALSE(
      loader.load("/b", "hrov_common/OnSharedThread", remap, {"no_such_pkg/NoSuchNodelet"}));
  EXPECT_FALSE(
      loader.load("/c", "hrov_common/OnSharedThread", remap, {"hrov_common/OnSharedThread"}));
  EXPECT_TRUE(loader.listLoadedNodelets().empty());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // A rostest (test/shared_callback_thread.test): the nodelets' node handles need a master.
  ros::init(argc, argv, "shared_callback_thread_test");
  return RUN_ALL_TESTS();
}
