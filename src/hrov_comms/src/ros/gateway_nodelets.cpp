// The two gateways of the acoustic virtual tether as nodelets of their own, for the deployment
// with two ROS masters (thesis 7.2: ship and vehicle joined only by the modems). Each talks to
// its modem through the AT command subset over TCP (ReconnectingAtModem: a real S2C modem, or
// the modem_emulator process in simulation), so nothing but the acoustic frames crosses between
// the masters. The single-master default (AcousticLinkNodelet) is unchanged.
//
// Common private parameters (validated, unknown keys refused; gateway_params.h): the whole of
// config/acoustic.yaml (key_file, create_key_if_missing, schema_file, codebook_file, mac_bits,
// geo/*, modem/* -- of which the packet sizes are used --, vehicle/*, topside/*), plus
//   modem_host (127.0.0.1), modem_port (required), tick_rate_hz (20: gateway steps, wall timer),
//   post_position (true: send AT@HRPOS, the emulator's position extension; false for a real modem,
//   which would answer ERROR), position_rate_hz (2).
// VehicleGatewayNodelet, in addition:
//   lockstep_participant ("": not a participant): when set, step on sim/ground_truth instead of
//     the timer and acknowledge each tick on /sim/step_ack under that name (`acoustic` in
//     hrov_bringup/sim.launch); the posted position is then the ground truth. Otherwise the
//     posted position is position_topic's.
//   position_topic (hrov/nav/state, hrov_msgs/NavState).
// TopsideGatewayNodelet, in addition:
//   ship_topic (topside/ship/position, geometry_msgs/PointStamped, local NED): ship position,
//     sent in the operator frames and posted to the emulator; ship_ned ([n, e, d], optional)
//     is a fixed one used until a message arrives.
// Gateway time: ros::Time::now() (simulation time when use_sim_time is set). The modem (or the
// emulator) runs on the wall clock.
#include <geometry_msgs/PointStamped.h>
#include <hrov_msgs/NavState.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "acoustic_gateways.h"
#include "gateway_params.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_comms/at_modem.h"

namespace hrov_comms {

namespace {
// Connection state changes, logged once each.
void logConnection(const char* who, ReconnectingAtModem& m, bool& was) {
  const bool now = m.connected();
  if (now && !was) ROS_INFO("%s: modem %s connected", who, m.where().c_str());
  if (!now && was)
    ROS_WARN("%s: modem %s lost (%s): reconnecting", who, m.where().c_str(), m.lastError().c_str());
  if (!now && !was)
    ROS_WARN_THROTTLE(10.0, "%s: waiting for modem %s (%s)", who, m.where().c_str(),
                      m.lastError().c_str());
  was = now;
}
}  // namespace

// What both gateway nodelets share: the modem link, the gateway, the position posted to the
// emulator (the vehicle's or the ship's, AT@HRPOS, at most position_rate_hz; a real modem
// answers ERROR, which is only counted), the parameters and the locked step.
template <class Gateway>
class GatewayNodelet : public nodelet::Nodelet {
 protected:
  explicit GatewayNodelet(const char* who, const char* side) : who_(who), side_(side) {}

  // Reads and checks every parameter, then builds the modem link, the shared configuration
  // and the gateway.
  void setUp(ros::NodeHandle& nh, const ros::NodeHandle& pnh, const char* default_participant) {
    hrov::ParamLoader p(pnh, std::string("hrov_comms/") +
                                 (side_ == std::string("vehicle") ? "Vehicle" : "Topside") +
                                 "GatewayNodelet");
    const GatewayFileOptions file = readGatewayFile(p);
    tcp_ = readTcpGatewayOptions(p, side_);
    lockstep_.init(nh, p, default_participant);
    p.finish();
    modem_ = std::make_unique<ReconnectingAtModem>(tcp_.modem_host, tcp_.modem_port, 2,
                                                   file.modem.max_burst_bytes,
                                                   file.modem.max_instant_bytes);
    std::vector<LogLine> logs;
    shared_ = std::make_shared<GatewayShared>(GatewayShared::load(file.shared, &logs));
    printLogs(logs);
    makeGateway(nh, file);
  }
  virtual void makeGateway(ros::NodeHandle& nh, const GatewayFileOptions& file) = 0;

  // Steps the gateway on a wall timer, at the current ROS time.
  void startTimer(ros::NodeHandle& nh) {
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / tcp_.tick_rate_hz),
                                [this](const ros::WallTimerEvent&) {
                                  std::lock_guard<std::mutex> lk(mu_);
                                  step(ros::Time::now().toSec());
                                });
  }
  // One tick: poll the modem (connecting if needed), publish, send what is due, post the
  // position. Under mu_.
  void step(double now) {
    try {
      gateway_->tick(now);
      logConnection(who_, *modem_, connected_);
      const auto wall = ros::WallTime::now();
      if (tcp_.post_position && position_ && modem_->connected() &&
          (wall - last_post_).toSec() >= 1.0 / tcp_.position_rate_hz) {
        modem_->postPosition(*position_);
        last_post_ = wall;
      }
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "%s: %s", who_, e.what());
    }
  }

  const char* who_;
  const char* side_;
  TcpGatewayOptions tcp_;
  hrov::LockstepParticipant lockstep_;
  std::mutex mu_;
  std::unique_ptr<ReconnectingAtModem> modem_;
  std::shared_ptr<GatewayShared> shared_;
  std::unique_ptr<Gateway> gateway_;
  std::optional<Vec3> position_;  // posted to the emulator (AT@HRPOS)
  bool connected_ = false;
  ros::WallTime last_post_;
  ros::WallTimer timer_;
};

class VehicleGatewayNodelet : public GatewayNodelet<VehicleGatewayRos> {
 public:
  VehicleGatewayNodelet() : GatewayNodelet("vehicle gateway", "vehicle") {}

 private:
  void makeGateway(ros::NodeHandle& nh, const GatewayFileOptions& file) override {
    gateway_ = std::make_unique<VehicleGatewayRos>(nh, file.vehicle, file.frames, shared_, *modem_);
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      setUp(nh, pnh, "");
      if (lockstep_.active()) {
        tick_sub_ = nh.subscribe("sim/ground_truth", 10, &VehicleGatewayNodelet::onGroundTruth,
                                 this, ros::TransportHints().tcpNoDelay());
      } else {
        pos_sub_ = nh.subscribe<hrov_msgs::NavState>(
            tcp_.position_topic, 2, [this](const hrov_msgs::NavState::ConstPtr& m) {
              std::lock_guard<std::mutex> lk(mu_);
              position_ = Vec3{m->north, m->east, m->depth};
            });
        startTimer(nh);
      }
      NODELET_INFO("vehicle gateway: modem %s over TCP (AT commands), %s", modem_->where().c_str(),
                   lockstep_.active() ? "lockstep on sim/ground_truth" : "wall timer");
    } catch (const std::exception& e) {
      NODELET_FATAL("vehicle gateway: %s", e.what());
      throw std::runtime_error(std::string("vehicle gateway: ") + e.what());
    }
  }

  void onGroundTruth(const hrov_msgs::NavState::ConstPtr& gt) {
    std::lock_guard<std::mutex> lk(mu_);
    position_ = Vec3{gt->north, gt->east, gt->depth};
    step(gt->header.stamp.toSec());
    lockstep_.ack(gt->header.stamp);
  }

  ros::Subscriber tick_sub_, pos_sub_;
};

class TopsideGatewayNodelet : public GatewayNodelet<TopsideGatewayRos> {
 public:
  TopsideGatewayNodelet() : GatewayNodelet("topside gateway", "topside") {}

 private:
  void makeGateway(ros::NodeHandle& nh, const GatewayFileOptions& file) override {
    gateway_ = std::make_unique<TopsideGatewayRos>(nh, file.topside, file.frames, shared_, *modem_);
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      setUp(nh, pnh, "");
      if (tcp_.ship_ned.size() == 3)
        setShip(Vec3{tcp_.ship_ned[0], tcp_.ship_ned[1], tcp_.ship_ned[2]});
      ship_sub_ = nh.subscribe<geometry_msgs::PointStamped>(
          tcp_.ship_topic, 2, [this](const geometry_msgs::PointStamped::ConstPtr& m) {
            std::lock_guard<std::mutex> lk(mu_);
            setShip(Vec3{m->point.x, m->point.y, m->point.z});
          });
      startTimer(nh);
      NODELET_INFO("topside gateway: modem %s over TCP (AT commands)", modem_->where().c_str());
    } catch (const std::exception& e) {
      NODELET_FATAL("topside gateway: %s", e.what());
      throw std::runtime_error(std::string("topside gateway: ") + e.what());
    }
  }

  // The ship is the topside's posted position.
  void setShip(const Vec3& s) {
    position_ = s;
    gateway_->setShip(s);
  }

  ros::Subscriber ship_sub_;
};

}  // namespace hrov_comms

PLUGINLIB_EXPORT_CLASS(hrov_comms::VehicleGatewayNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(hrov_comms::TopsideGatewayNodelet, nodelet::Nodelet)
