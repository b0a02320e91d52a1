// The two gateways of the acoustic virtual tether as nodelets of their own, for the deployment
// with two ROS masters (thesis 7.2: ship and vehicle joined only by the modems). Each talks to
// its modem through the AT command subset over TCP (ReconnectingAtModem: a real S2C modem, or
// the modem_emulator process in simulation), so nothing but the acoustic frames crosses between
// the masters. The single-master default (AcousticLinkNodelet) is unchanged.
//
// Common private parameters: the gateway parameters of config/acoustic.yaml (key_file,
// create_key_if_missing, schema_file, codebook_file, mac_bits, geo/*, and the `vehicle/` or
// `topside/` subtree), plus
//   modem_host (127.0.0.1), modem_port (required), tick_rate_hz (20: gateway steps, wall timer),
//   post_position (true: send AT@HRPOS, the emulator's position extension; false for a real modem,
//   which would answer ERROR), position_rate_hz (2).
// VehicleGatewayNodelet, in addition:
//   lockstep (false): step on /sim/ground_truth instead of the timer and acknowledge each tick on
//     /sim/step_ack as `participant` (acoustic), for hrov_bringup/sim.launch; the posted position
//     is then the ground truth. Otherwise the posted position is position_topic's.
//   position_topic (/hrov/nav/state, hrov_msgs/NavState).
// TopsideGatewayNodelet, in addition:
//   ship_topic (/topside/ship/position, geometry_msgs/PointStamped, local NED): ship position,
//     sent in the operator frames and posted to the emulator; ship_ned ([n, e, d], optional)
//     is a fixed one used until a message arrives.
// Gateway time: ros::Time::now() (simulation time when use_sim_time is set). The modem (or the
// emulator) runs on the wall clock.
#include <geometry_msgs/PointStamped.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/StepAck.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "acoustic_gateways.h"
#include "hrov_comms/at_modem.h"

namespace hrov_comms {

namespace {
// Builds the TCP modem link from modem_host / modem_port and the packet sizes in modem/*.
std::unique_ptr<ReconnectingAtModem> makeModem(const ros::NodeHandle& pnh) {
  std::string host;
  int port = 0;
  pnh.param<std::string>("modem_host", host, "127.0.0.1");
  if (!pnh.getParam("modem_port", port) || port <= 0 || port > 65535)
    throw std::invalid_argument("parameter ~modem_port (1..65535) is required: the TCP port of this end's modem "
                                "(modem_emulator prints it)");
  int burst = static_cast<int>(kBurstPacketBytes), instant = static_cast<int>(kInstantPacketBytes);
  pnh.param("modem/max_burst_bytes", burst, burst);
  pnh.param("modem/max_instant_bytes", instant, instant);
  if (burst < 16 || instant < 16) throw std::invalid_argument("modem/max_burst_bytes and max_instant_bytes must be >= 16");
  return std::make_unique<ReconnectingAtModem>(host, port, 2, static_cast<size_t>(burst), static_cast<size_t>(instant));
}

// Connection state changes, logged once each.
void logConnection(const char* who, ReconnectingAtModem& m, bool& was) {
  const bool now = m.connected();
  if (now && !was) ROS_INFO("%s: modem %s connected", who, m.where().c_str());
  if (!now && was) ROS_WARN("%s: modem %s lost (%s): reconnecting", who, m.where().c_str(), m.lastError().c_str());
  if (!now && !was) ROS_WARN_THROTTLE(10.0, "%s: waiting for modem %s (%s)", who, m.where().c_str(), m.lastError().c_str());
  was = now;
}

// One tick of a gateway on its own master: poll the modem (connecting if needed), publish,
// send what is due, and post this end's position to the emulator at most rate_hz times a
// second (AT@HRPOS; a real modem answers ERROR, which is only counted).
struct PositionPoster {
  bool enabled = true;
  double rate_hz = 2.0;
  ros::WallTime last;
};

// The parameters both gateway nodelets share: position posting (~post_position,
// ~position_rate_hz) and their tick rate (~tick_rate_hz, returned).
double loadCommon(const ros::NodeHandle& pnh, PositionPoster& poster) {
  pnh.param("post_position", poster.enabled, true);
  pnh.param("position_rate_hz", poster.rate_hz, 2.0);
  double rate = 20.0;
  pnh.param("tick_rate_hz", rate, rate);
  if (!(rate > 0 && rate <= 1000)) throw std::invalid_argument("~tick_rate_hz must be in (0, 1000]");
  if (!(poster.rate_hz > 0)) throw std::invalid_argument("~position_rate_hz must be > 0");
  return rate;
}

template <class Gateway>
void stepGateway(const char* who, Gateway& gateway, ReconnectingAtModem& modem, bool& connected,
                 PositionPoster& poster, const std::optional<Vec3>& position, double now) {
  try {
    gateway.tick(now);
    logConnection(who, modem, connected);
    const auto wall = ros::WallTime::now();
    if (poster.enabled && position && modem.connected() && (wall - poster.last).toSec() >= 1.0 / poster.rate_hz) {
      modem.postPosition(*position);
      poster.last = wall;
    }
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s", who, e.what());
  }
}
}  // namespace

// What both gateway nodelets share: the modem link, the gateway, the position posted to the
// emulator (the vehicle's or the ship's), the common parameters and the locked step.
template <class Gateway>
class GatewayNodelet : public nodelet::Nodelet {
 protected:
  explicit GatewayNodelet(const char* who) : who_(who) {}

  // Modem, shared configuration and the gateway (parameters under ~`side`/); returns
  // ~tick_rate_hz.
  double setUp(ros::NodeHandle& nh, const ros::NodeHandle& pnh, const char* side) {
    modem_ = makeModem(pnh);
    shared_ = std::make_shared<GatewayShared>(GatewayShared::load(pnh));
    gateway_ = std::make_unique<Gateway>(nh, ros::NodeHandle(pnh, side), shared_, *modem_);
    return loadCommon(pnh, poster_);
  }
  // Steps the gateway on a wall timer, at the current ROS time.
  void startTimer(ros::NodeHandle& nh, double rate_hz) {
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / rate_hz), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lk(mu_);
      step(ros::Time::now().toSec());
    });
  }
  // Under mu_.
  void step(double now) { stepGateway(who_, *gateway_, *modem_, connected_, poster_, position_, now); }

  const char* who_;
  std::mutex mu_;
  std::unique_ptr<ReconnectingAtModem> modem_;
  std::shared_ptr<GatewayShared> shared_;
  std::unique_ptr<Gateway> gateway_;
  std::optional<Vec3> position_;  // posted to the emulator (AT@HRPOS)
  bool connected_ = false;
  PositionPoster poster_;
  ros::WallTimer timer_;
};

class VehicleGatewayNodelet : public GatewayNodelet<VehicleGateway> {
 public:
  VehicleGatewayNodelet() : GatewayNodelet("vehicle gateway") {}

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      const double rate = setUp(nh, pnh, "vehicle");
      pnh.param("lockstep", lockstep_, false);
      pnh.param<std::string>("participant", participant_, "acoustic");
      if (lockstep_) {
        ack_pub_ = nh.advertise<hrov_msgs::StepAck>("/sim/step_ack", 10);
        tick_sub_ = nh.subscribe("/sim/ground_truth", 10, &VehicleGatewayNodelet::onGroundTruth, this,
                                 ros::TransportHints().tcpNoDelay());
      } else {
        std::string topic;
        pnh.param<std::string>("position_topic", topic, "/hrov/nav/state");
        pos_sub_ = nh.subscribe<hrov_msgs::NavState>(topic, 2, [this](const hrov_msgs::NavState::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mu_);
          position_ = Vec3{m->north, m->east, m->depth};
        });
        startTimer(nh, rate);
      }
      NODELET_INFO("vehicle gateway: modem %s over TCP (AT commands), %s", modem_->where().c_str(),
                   lockstep_ ? "lockstep on /sim/ground_truth" : "wall timer");
    } catch (const std::exception& e) {
      NODELET_FATAL("vehicle gateway: %s", e.what());
      throw;
    }
  }

  void onGroundTruth(const hrov_msgs::NavState::ConstPtr& gt) {
    std::lock_guard<std::mutex> lk(mu_);
    position_ = Vec3{gt->north, gt->east, gt->depth};
    step(gt->header.stamp.toSec());
    hrov_msgs::StepAck a;
    a.header.stamp = gt->header.stamp;
    a.participant = participant_;
    ack_pub_.publish(a);
  }

  bool lockstep_ = false;
  std::string participant_;
  ros::Publisher ack_pub_;
  ros::Subscriber tick_sub_, pos_sub_;
};

class TopsideGatewayNodelet : public GatewayNodelet<TopsideGateway> {
 public:
  TopsideGatewayNodelet() : GatewayNodelet("topside gateway") {}

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      const double rate = setUp(nh, pnh, "topside");
      std::vector<double> ned;
      if (pnh.getParam("ship_ned", ned)) {
        if (ned.size() != 3 || !std::isfinite(ned[0]) || !std::isfinite(ned[1]) || !std::isfinite(ned[2]))
          throw std::invalid_argument("~ship_ned must be [north, east, down] in metres");
        setShip(Vec3{ned[0], ned[1], ned[2]});
      }
      std::string topic;
      pnh.param<std::string>("ship_topic", topic, "/topside/ship/position");
      ship_sub_ = nh.subscribe<geometry_msgs::PointStamped>(topic, 2, [this](const geometry_msgs::PointStamped::ConstPtr& m) {
        std::lock_guard<std::mutex> lk(mu_);
        setShip(Vec3{m->point.x, m->point.y, m->point.z});
      });
      startTimer(nh, rate);
      NODELET_INFO("topside gateway: modem %s over TCP (AT commands)", modem_->where().c_str());
    } catch (const std::exception& e) {
      NODELET_FATAL("topside gateway: %s", e.what());
      throw;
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
