// hrov_ardusub node: the thin ROS layer over VehicleInterface (the simulator's place on the
// real vehicle). /hrov/thrusters/command in; /hrov/sensors/ahrs, /hrov/sensors/depth,
// /hrov/vehicle/battery, /hrov/vehicle/autopilot out; alerts to the mode machine
// (/hrov/fsm/alert_request), its answers (/hrov/alert_response) release the hold; ~arm
// (std_srvs/SetBool) arms and disarms on the operator's request. SIGINT, SIGTERM and an
// exception all end in VehicleInterface::shutdown(): neutral, disarm, parameters restored.
// Parameters: node_options.h (config/ardusub.yaml); unknown keys are refused. Topic names are
// relative (resolved in the node's namespace: /hrov/... in the root one).
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <mutex>
#include <set>

#include "hrov_ardusub/vehicle_interface.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_control/allocation.h"
#include "hrov_msgs/Ahrs.h"
#include "hrov_msgs/Alert.h"
#include "hrov_msgs/AlertResponse.h"
#include "hrov_msgs/AutopilotStatus.h"
#include "hrov_msgs/Depth.h"
#include "hrov_msgs/ThrusterRpm.h"
#include "hrov_msgs/Wrench6.h"
#include "node_options.h"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

using hrov_ardusub::InterfaceAlert;
using hrov_ardusub::InterfaceConfig;
using hrov_ardusub::VehicleInterface;

// Wrench mode: the stack's full authority along X, Y, Z and N (the largest wrench along each
// axis that hrov_control's allocation gives within the thruster limits, the smaller of the two
// senses), which MANUAL_CONTROL's +-1 stands for.
std::array<double, 4> wrenchAuthority(const hrov::ThrusterLayout& layout) {
  const hrov_control::ThrustAllocator alloc(layout);  // validates the curve
  const int rows[4] = {0, 1, 2, 5};
  std::array<double, 4> out{};
  for (int i = 0; i < 4; ++i) {
    double a = 1e9;
    for (double sign : {1.0, -1.0}) {
      Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
      tau[rows[i]] = sign * 1e4;
      a = std::min(a, 1e4 * alloc.allocate(tau).scale);
    }
    out[i] = a;
  }
  return out;
}

// Local steady-clock stamps -> ROS time (wall clock on the vehicle).
ros::Time toRos(double stamp, double now_steady) {
  return ros::Time::now() - ros::Duration(std::max(0.0, now_steady - stamp));
}

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "ardusub", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<VehicleInterface> vi;
  bool wrench_mode = false;
  std::string flight_mode_wanted;
  std::array<double, 4> authority{};
  hrov::FrameIds frames;
  try {
    hrov::ParamLoader params(pnh, "hrov_ardusub/ardusub_node");
    const char* home = std::getenv("HOME");
    const hrov_ardusub::ArdusubNodeOptions opts =
        hrov_ardusub::readArdusubOptions(params, home ? home : "/tmp");
    params.finish();
    const InterfaceConfig& cfg = opts.interface;
    frames = opts.frames;
    vi = std::make_unique<VehicleInterface>(cfg);
    wrench_mode = cfg.mode == InterfaceConfig::Mode::Wrench;
    flight_mode_wanted = hrov_ardusub::arduSubModeName(cfg.flight_mode);
    if (wrench_mode) {
      authority = wrenchAuthority(opts.layout);
      ROS_INFO("ardusub: wrench mode; full authority X %.1f N, Y %.1f N, Z %.1f N, N %.1f N m",
               authority[0], authority[1], authority[2], authority[3]);
    }
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  ros::Publisher ahrs_pub = nh.advertise<hrov_msgs::Ahrs>("hrov/sensors/ahrs", 10);
  ros::Publisher depth_pub = nh.advertise<hrov_msgs::Depth>("hrov/sensors/depth", 10);
  ros::Publisher batt_pub = nh.advertise<sensor_msgs::BatteryState>("hrov/vehicle/battery", 2);
  ros::Publisher ap_pub = nh.advertise<hrov_msgs::AutopilotStatus>("hrov/vehicle/autopilot", 2);
  ros::Publisher alert_pub = nh.advertise<hrov_msgs::Alert>("hrov/fsm/alert_request", 10);
  ros::Publisher note_pub = nh.advertise<std_msgs::String>("hrov/logbook_note", 10);
  std::mutex alert_mu;
  std::set<std::string> our_alert_texts;
  std::set<uint32_t> our_alert_ids;

  vi->on_log = [&](const std::string& s) {
    ROS_INFO("%s", s.c_str());
    std_msgs::String n;
    n.data = s;
    note_pub.publish(n);
  };
  vi->on_alert = [&](const InterfaceAlert& a) {
    ROS_WARN("ardusub alert: %s", a.text.c_str());
    hrov_msgs::Alert m;
    m.header.stamp = ros::Time::now();
    m.type = hrov_msgs::Alert::TYPE_OTHER;
    m.text = "vehicle: " + a.text;
    m.options = {"continue"};
    m.stops_vehicle = a.stops_vehicle;
    m.value = a.value;
    {
      std::lock_guard<std::mutex> lk(alert_mu);
      our_alert_texts.insert(m.text);
    }
    alert_pub.publish(m);
  };
  vi->on_ahrs = [&](const hrov_ardusub::AhrsSample& s) {
    hrov_msgs::Ahrs m;
    m.header.stamp = toRos(s.stamp, steadyNow());
    m.header.frame_id = frames.base_frd;
    m.roll = s.roll;
    m.pitch = s.pitch;
    m.yaw = s.yaw;
    m.p = s.p;
    m.q = s.q;
    m.r = s.r;
    ahrs_pub.publish(m);
  };
  vi->on_depth = [&](double stamp, double depth) {
    hrov_msgs::Depth m;
    m.header.stamp = toRos(stamp, steadyNow());
    m.header.frame_id = frames.base_frd;
    m.depth = depth;
    depth_pub.publish(m);
  };
  hrov_ardusub::AutopilotStatus last_status;
  vi->on_status = [&](const hrov_ardusub::AutopilotStatus& s) { last_status = s; };

  ros::Subscriber cmd_sub;
  if (!wrench_mode) {
    cmd_sub = nh.subscribe<hrov_msgs::ThrusterRpm>(
        "hrov/thrusters/command", 10,
        [&](const hrov_msgs::ThrusterRpm::ConstPtr& m) {
          try {
            vi->setThrusterRpm(m->rpm);
          } catch (const std::invalid_argument& e) {
            ROS_ERROR_THROTTLE(5.0, "ardusub: thruster command refused: %s", e.what());
          }
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  } else {
    cmd_sub = nh.subscribe<hrov_msgs::Wrench6>(
        "hrov/control/wrench", 10,
        [&](const hrov_msgs::Wrench6::ConstPtr& m) {
          try {
            vi->setWrench({{m->tau[0] / authority[0], m->tau[1] / authority[1],
                            m->tau[2] / authority[2], m->tau[5] / authority[3]}});
          } catch (const std::invalid_argument& e) {
            ROS_ERROR_THROTTLE(5.0, "ardusub: wrench command refused: %s", e.what());
          }
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  // The mode machine assigns the ids: remember those of our alerts, release on their answer.
  ros::Subscriber alerts_sub =
      nh.subscribe<hrov_msgs::Alert>("hrov/alerts", 10, [&](const hrov_msgs::Alert::ConstPtr& a) {
        std::lock_guard<std::mutex> lk(alert_mu);
        if (our_alert_texts.count(a->text)) our_alert_ids.insert(a->id);
      });
  ros::Subscriber resp_sub = nh.subscribe<hrov_msgs::AlertResponse>(
      "hrov/alert_response", 10, [&](const hrov_msgs::AlertResponse::ConstPtr& r) {
        bool ours = false;
        {
          // Not holding alert_mu while calling into the interface: its callbacks (on_alert)
          // take alert_mu with the interface's lock held.
          std::lock_guard<std::mutex> lk(alert_mu);
          ours = our_alert_ids.erase(r->alert_id) > 0;
        }
        if (ours) vi->clearHold();
      });
  ros::ServiceServer arm_srv =
      pnh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
          "arm", [&](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
            std::string why;
            res.success = vi->requestArm(req.data, &why);
            res.message = res.success ? (req.data ? "arm requested" : "disarm requested") : why;
            return true;
          });

  ros::AsyncSpinner spinner(1);
  spinner.start();
  int rc = 0;
  try {
    vi->start();
    ros::WallTime last_pub;
    while (!g_stop && ros::ok()) {
      vi->spinOnce(10);
      const ros::WallTime now = ros::WallTime::now();
      if ((now - last_pub).toSec() >= 0.5) {
        last_pub = now;
        hrov_msgs::AutopilotStatus m;
        m.header.stamp = ros::Time::now();
        m.heartbeat_alive = vi->heartbeatAlive();
        m.armed = vi->armed();
        m.custom_mode = last_status.custom_mode;
        m.flight_mode = hrov_ardusub::arduSubModeName(last_status.custom_mode);
        m.flight_mode_wanted = flight_mode_wanted;
        m.flight_mode_confirmed = vi->flightModeConfirmed();
        m.heartbeat_age_s = vi->heartbeatAge();
        m.battery_voltage = float(last_status.battery_voltage);
        m.battery_remaining =
            last_status.battery_remaining < 0 ? NAN : last_status.battery_remaining / 100.0f;
        m.system_status = last_status.system_status;
        m.passthrough = hrov_ardusub::ParamSwitch::stateName(vi->switchState());
        m.neutral_reason = vi->neutralReason();
        const auto pwm = vi->lastPwm();
        m.pwm_us.assign(pwm.begin(), pwm.end());
        const auto st = vi->linkStats();
        m.frames_ok = st.frames_ok;
        m.bad_crc = st.bad_crc;
        m.frames_foreign = st.frames_foreign;
        m.garbage_bytes = st.garbage_bytes;
        ap_pub.publish(m);
        sensor_msgs::BatteryState b;
        b.header.stamp = m.header.stamp;
        b.voltage = float(last_status.battery_voltage);
        b.current = float(last_status.battery_current);
        b.percentage = m.battery_remaining;
        b.present = true;
        batt_pub.publish(b);
      }
    }
  } catch (const std::exception& e) {
    ROS_FATAL("ardusub: %s; shutting the vehicle interface down", e.what());
    rc = 1;
  }
  const bool ok = vi->shutdown(5.0);
  spinner.stop();
  ros::shutdown();
  return ok ? rc : 2;
}
