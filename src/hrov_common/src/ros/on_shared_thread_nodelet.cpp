// hrov_common/OnSharedThread: loads another nodelet into the same manager with its callbacks on
// the manager's one shared callback thread (hrov_common/ros/shared_callback_thread.h).
//
//   nodelet load hrov_common/OnSharedThread MANAGER [--no-bond] TYPE [TYPE's arguments]
//
// The loaded nodelet keeps this nodelet's name, remappings and parameters, so that it is the
// nodelet TYPE loaded under that name, only served by the shared thread instead of the
// manager's worker pool (its single-threaded and its multi-threaded queue are both the shared
// one). sim.launch uses it for the lockstep chain (`shared_thread` argument).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/class_loader.hpp>

#include <memory>
#include <stdexcept>
#include <string>

#include "hrov_common/ros/shared_callback_thread.h"

namespace hrov {

namespace {
// One plugin loader for the process, never destroyed: the libraries it opened must stay loaded
// as long as any instance lives, also during static destruction at exit.
pluginlib::ClassLoader<nodelet::Nodelet>& pluginLoader() {
  static auto* loader = new pluginlib::ClassLoader<nodelet::Nodelet>("nodelet", "nodelet::Nodelet");
  return *loader;
}
}  // namespace

class OnSharedThreadNodelet : public nodelet::Nodelet {
 public:
  ~OnSharedThreadNodelet() override {
    inner_.reset();   // its subscriptions leave the shared queue first
    thread_.reset();  // then the thread stops if this was its last nodelet
  }

 private:
  // The manager swallows an exception from init (nodelet::Loader::load returns false and says
  // why only at debug level), so the reason is logged here first.
  [[noreturn]] void fail(const std::string& why) const {
    const std::string what = "hrov_common/OnSharedThread '" + getName() + "': " + why;
    NODELET_FATAL("%s", what.c_str());
    throw std::runtime_error(what);
  }

  void onInit() override {
    const nodelet::V_string& argv = getMyArgv();
    if (argv.empty())
      fail(
          "no nodelet type to load (arguments: TYPE [TYPE's arguments], e.g. hrov_nav/NavNodelet)");
    const std::string& type = argv.front();
    if (type == "hrov_common/OnSharedThread") fail("cannot load itself");
    try {
      inner_ = pluginLoader().createInstance(type);
    } catch (const pluginlib::PluginlibException& e) {
      fail("cannot load nodelet type '" + type + "': " + e.what());
    }
    thread_ = SharedCallbackThread::acquire();
    const nodelet::V_string rest(argv.begin() + 1, argv.end());
    inner_->init(getName(), getRemappingArgs(), rest, thread_->queue(), thread_->queue());
    NODELET_DEBUG("hrov_common/OnSharedThread: %s (%s) on the shared callback thread",
                  getName().c_str(), type.c_str());
  }

  std::shared_ptr<SharedCallbackThread> thread_;
  boost::shared_ptr<nodelet::Nodelet> inner_;
};

}  // namespace hrov

PLUGINLIB_EXPORT_CLASS(hrov::OnSharedThreadNodelet, nodelet::Nodelet)
