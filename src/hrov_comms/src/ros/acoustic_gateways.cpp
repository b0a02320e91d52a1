// ROS layer of the acoustic gateways; see acoustic_gateways.h. The link protocol itself is in
// the ROS-free core (src/core/gateway.cpp).
#include "acoustic_gateways.h"

#include <hrov_msgs/AvoidanceStatus.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>

#include "msg_conversion.h"

namespace hrov_comms {

namespace {
// A subscription that hands the converted message to `f` under `mu`.
template <class M, class F>
ros::Subscriber sub(ros::NodeHandle& nh, const std::string& topic, uint32_t queue, std::mutex& mu,
                    F f, bool no_delay = true) {
  return nh.subscribe<M>(
      topic, queue,
      [&mu, f](const typename M::ConstPtr& m) {
        std::lock_guard<std::mutex> lk(mu);
        f(m);
      },
      ros::VoidConstPtr(), no_delay ? ros::TransportHints().tcpNoDelay() : ros::TransportHints());
}

std_msgs::String text(const std::string& s) {
  std_msgs::String m;
  m.data = s;
  return m;
}
}  // namespace

void printLogs(const std::vector<LogLine>& logs) {
  for (const LogLine& l : logs) switch (l.level) {
      case LogLine::kDebug:
        ROS_DEBUG("%s", l.text.c_str());
        break;
      case LogLine::kInfo:
        ROS_INFO("%s", l.text.c_str());
        break;
      case LogLine::kWarn:
        ROS_WARN("%s", l.text.c_str());
        break;
      case LogLine::kError:
        ROS_ERROR("%s", l.text.c_str());
        break;
    }
}

// ------------------------------------------------------------------------------ vehicle

VehicleGatewayRos::VehicleGatewayRos(ros::NodeHandle& nh, const VehicleRosOptions& o,
                                     const hrov::FrameIds& frames,
                                     std::shared_ptr<GatewayShared> shared, ModemLink& modem)
    : core_(std::move(shared), modem, o.core), frames_(frames) {
  stats_pub_ = nh.advertise<hrov_msgs::LinkStats>("hrov/comms/link_stats", 100);
  wp_pub_ = nh.advertise<hrov_msgs::Waypoint>("hrov/control/waypoint", 10);
  mission_pub_ = nh.advertise<hrov_msgs::Mission>("hrov/control/mission", 10);
  task_cmd_pub_ = nh.advertise<std_msgs::String>("hrov/control/task_command", 10);
  joy_pub_ = nh.advertise<hrov_msgs::References>("hrov/refs/joystick", 10);
  mode_req_pub_ = nh.advertise<hrov_msgs::ModeRequest>("hrov/mode_request", 10);
  conf_refuse_pub_ = nh.advertise<hrov_msgs::ModeConfirmation>("hrov/mode_confirmation", 10);
  answer_pub_ = nh.advertise<hrov_msgs::AlertResponse>("hrov/alert_response", 10);
  ship_pub_ = nh.advertise<geometry_msgs::PointStamped>("hrov/comms/ship", 1, true);
  avoid_pub_ = nh.advertise<std_msgs::Bool>("hrov/avoidance/enable", 1, true);
  detect_pub_ = nh.advertise<hrov_msgs::FaultDetection>("hrov/faults/detections", 10);
  VehicleGateway& c = core_;
  subs_.push_back(sub<hrov_msgs::NavState>(nh, "hrov/nav/state", 2, mu_,
                                           [&c](auto& m) { c.onNav(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::OperationalMode>(nh, "hrov/mode", 10, mu_,
                                                  [&c](auto& m) { c.onMode(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::TaskStatus>(nh, "hrov/control/task_status", 20, mu_,
                                             [&c](auto& m) { c.onTask(fromMsg(*m)); }));
  subs_.push_back(
      sub<hrov_msgs::Alert>(nh, "hrov/alerts", 10, mu_, [&c](auto& m) { c.onAlert(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::ModeConfirmation>(
      nh, "hrov/mode_confirmation", 10, mu_, [&c](auto& m) { c.onConfirmation(fromMsg(*m)); }));
  subs_.push_back(sub<std_msgs::String>(nh, "hrov/control/errors", 10, mu_,
                                        [&c](auto& m) { c.onControlError(m->data); }));
  // Closest obstacle distance (Table A.3 obstacle_distance): the sonar detector's
  // std_msgs/Float64 (+inf when none) or the avoidance status's closest_distance_m.
  auto obstacle = [&c](double d) { c.onObstacle(ros::Time::now().toSec(), d); };
  if (!o.obstacle_distance_topic.empty()) {
    const std::string& t = o.obstacle_distance_topic;
    if (o.obstacle_distance_type == "std_msgs/Float64")
      subs_.push_back(sub<std_msgs::Float64>(
          nh, t, 2, mu_, [obstacle](auto& m) { obstacle(m->data); }, false));
    else if (o.obstacle_distance_type == "std_msgs/Float32")
      subs_.push_back(sub<std_msgs::Float32>(
          nh, t, 2, mu_, [obstacle](auto& m) { obstacle(m->data); }, false));
    else
      subs_.push_back(sub<hrov_msgs::AvoidanceStatus>(
          nh, t, 2, mu_, [obstacle](auto& m) { obstacle(m->closest_distance_m); }, false));
  }
  // Image request of the wired link (relayed from topside/cmd/image_request while tethered);
  // untethered the same request comes in the operator's frames.
  subs_.push_back(sub<hrov_msgs::ImageRequest>(
      nh, o.image_request_topic, 10, mu_, [&c](auto& m) { c.onWiredImageRequest(fromMsg(*m)); }));
  subs_.push_back(sub<sensor_msgs::Image>(
      nh, o.sonar_topic, 1, mu_, [&c](auto& m) { c.onSonarImage(fromMsg(m)); }, false));
  subs_.push_back(sub<sensor_msgs::Image>(
      nh, o.camera_topic, 1, mu_, [&c](auto& m) { c.onCameraImage(fromMsg(m)); }, false));
}

void VehicleGatewayRos::tick(double now) {
  std::lock_guard<std::mutex> lk(mu_);
  publish(core_.tick(now));
}

void VehicleGatewayRos::publish(const StepOutput& out) {
  printLogs(out.logs);
  for (const Output& o : out.outputs) {
    if (auto* s = std::get_if<LinkStatsData>(&o))
      stats_pub_.publish(toMsg(*s));
    else if (auto* w = std::get_if<WaypointData>(&o))
      wp_pub_.publish(toMsg(*w, frames_));
    else if (auto* m = std::get_if<MissionData>(&o))
      mission_pub_.publish(toMsg(*m));
    else if (auto* t = std::get_if<TaskCommand>(&o))
      task_cmd_pub_.publish(text(t->data));
    else if (auto* r = std::get_if<RefsData>(&o))
      joy_pub_.publish(toMsg(*r, frames_));
    else if (auto* q = std::get_if<ModeRequestData>(&o))
      mode_req_pub_.publish(toMsg(*q));
    else if (auto* c = std::get_if<ModeConfirmationData>(&o))
      conf_refuse_pub_.publish(toMsg(*c));
    else if (auto* a = std::get_if<AlertAnswer>(&o))
      answer_pub_.publish(toMsg(*a));
    else if (auto* p = std::get_if<ShipPosition>(&o))
      ship_pub_.publish(toMsg(*p, frames_));
    else if (auto* e = std::get_if<AvoidanceEnable>(&o)) {
      std_msgs::Bool b;
      b.data = e->data;
      avoid_pub_.publish(b);
    } else if (auto* f = std::get_if<FaultDetectionData>(&o))
      detect_pub_.publish(toMsg(*f));
    else
      ROS_ERROR_THROTTLE(10.0, "acoustic: vehicle gateway output %zu has no topic", o.index());
  }
}

// ------------------------------------------------------------------------------ topside

TopsideGatewayRos::TopsideGatewayRos(ros::NodeHandle& nh, const TopsideRosOptions& o,
                                     const hrov::FrameIds& frames,
                                     std::shared_ptr<GatewayShared> shared, ModemLink& modem)
    : core_(std::move(shared), modem, o.core), frames_(frames) {
  stats_pub_ = nh.advertise<hrov_msgs::LinkStats>("topside/link/stats", 100);
  nav_pub_ = nh.advertise<hrov_msgs::NavState>("topside/nav/state", 10);
  mode_pub_ = nh.advertise<hrov_msgs::OperationalMode>("topside/mode", 10, true);
  confirm_pub_ = nh.advertise<hrov_msgs::ModeConfirmation>("topside/mode_confirmation", 10, true);
  alerts_pub_ = nh.advertise<hrov_msgs::Alert>("topside/alerts", 10, true);
  task_pub_ = nh.advertise<hrov_msgs::TaskStatus>("topside/task_status", 10);
  errors_pub_ = nh.advertise<std_msgs::String>("topside/control/errors", 10);
  obstacle_pub_ = nh.advertise<std_msgs::Float64>("topside/obstacle_distance", 10);
  sonar_image_pub_ = nh.advertise<sensor_msgs::Image>(o.sonar_image_topic, 1);
  camera_image_pub_ = nh.advertise<sensor_msgs::Image>(o.camera_image_topic, 1);
  raw_image_pub_ = nh.advertise<hrov_msgs::LinkImage>("topside/link/image", 10);
  // decode an image only for a subscriber of its topic
  core_.setDecodeWanted([this](int kind) {
    return (kind == 0 ? sonar_image_pub_ : camera_image_pub_).getNumSubscribers() > 0;
  });
  TopsideGateway& c = core_;
  subs_.push_back(sub<hrov_msgs::Waypoint>(nh, "topside/cmd/waypoint", 10, mu_,
                                           [&c](auto& m) { c.onWaypoint(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::Mission>(nh, "topside/cmd/mission", 10, mu_,
                                          [&c](auto& m) { c.onMission(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::ModeRequest>(nh, "topside/cmd/mode_request", 10, mu_,
                                              [&c](auto& m) { c.onModeRequest(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::AlertResponse>(nh, "topside/cmd/alert_response", 10, mu_,
                                                [&c](auto& m) { c.onAlertAnswer(fromMsg(*m)); }));
  subs_.push_back(sub<hrov_msgs::References>(nh, "topside/cmd/joystick", 10, mu_, [&c](auto& m) {
    c.onJoystick(fromMsg(*m), ros::Time::now().toSec());
  }));
  subs_.push_back(sub<std_msgs::String>(
      nh, "topside/cmd/task_command", 10, mu_, [&c](auto& m) { c.onTaskCommand(m->data); }, false));
  // The console's image request (hrov_operator console_model.send_image_request): source,
  // compression ratio (1:R), ROI and ROI shift; carried in every frame from then on.
  subs_.push_back(sub<hrov_msgs::ImageRequest>(nh, "topside/cmd/image_request", 10, mu_,
                                               [&c](auto& m) { c.onImageRequest(fromMsg(*m)); }));
  subs_.push_back(sub<std_msgs::Bool>(
      nh, "topside/cmd/avoidance_enable", 10, mu_, [&c](auto& m) { c.onAvoidanceEnable(m->data); },
      false));
}

void TopsideGatewayRos::setShip(const Vec3& s) {
  std::lock_guard<std::mutex> lk(mu_);
  core_.setShip(s);
}

void TopsideGatewayRos::tick(double now) {
  std::lock_guard<std::mutex> lk(mu_);
  publish(core_.tick(now));
}

void TopsideGatewayRos::publish(const StepOutput& out) {
  printLogs(out.logs);
  for (const Output& o : out.outputs) {
    if (auto* s = std::get_if<LinkStatsData>(&o))
      stats_pub_.publish(toMsg(*s));
    else if (auto* n = std::get_if<NavData>(&o))
      nav_pub_.publish(toMsg(*n, frames_));
    else if (auto* m = std::get_if<ModeData>(&o))
      mode_pub_.publish(toMsg(*m));
    else if (auto* c = std::get_if<ModeConfirmationData>(&o))
      confirm_pub_.publish(toMsg(*c));
    else if (auto* a = std::get_if<AlertData>(&o))
      alerts_pub_.publish(toMsg(*a));
    else if (auto* t = std::get_if<TaskData>(&o))
      task_pub_.publish(toMsg(*t, frames_));
    else if (auto* e = std::get_if<ControlError>(&o))
      errors_pub_.publish(text(e->data));
    else if (auto* d = std::get_if<ObstacleDistance>(&o)) {
      std_msgs::Float64 f;
      f.data = d->data;
      obstacle_pub_.publish(f);
    } else if (auto* li = std::get_if<LinkImageData>(&o))
      raw_image_pub_.publish(toMsg(*li));
    else if (auto* im = std::get_if<DecodedImage>(&o))
      (im->kind == 0 ? sonar_image_pub_ : camera_image_pub_).publish(toMsg(*im, frames_));
    else
      ROS_ERROR_THROTTLE(10.0, "acoustic: topside gateway output %zu has no topic", o.index());
  }
}

}  // namespace hrov_comms
