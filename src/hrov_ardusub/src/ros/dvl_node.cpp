// hrov_ardusub dvl_node: the Water Linked DVL-A50 on the real vehicle (thin ROS layer over
// DvlClient). Publishes /hrov/sensors/dvl (hrov_msgs/Dvl, as hrov_sim does), the altimeter
// /hrov/sensors/altimeter (sensor_msgs/Range, +inf without bottom lock, REP 117) and the full
// report /hrov/sensors/dvl_report; services ~reset_dead_reckoning, ~calibrate_gyro.
// Parameters: node_options.h (host, port, mounting_yaw_deg, frames); unknown keys are refused.
#include <ros/ros.h>
#include <sensor_msgs/Range.h>
#include <std_srvs/Trigger.h>

#include <limits>

#include "hrov_ardusub/dvl_a50.h"
#include "hrov_msgs/Dvl.h"
#include "hrov_msgs/DvlReport.h"
#include "node_options.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "dvl");
  ros::NodeHandle nh, pnh("~");
  std::string host;
  int port = 0;
  hrov::FrameIds frames;
  std::unique_ptr<hrov_ardusub::DvlClient> dvl;
  try {
    hrov::ParamLoader params(pnh, "hrov_ardusub/dvl_node");
    const hrov_ardusub::DvlNodeOptions opts = hrov_ardusub::readDvlOptions(params);
    params.finish();
    host = opts.host;
    port = opts.port;
    frames = opts.frames;
    opts.dvl.validate();
    dvl = std::make_unique<hrov_ardusub::DvlClient>(host, port, opts.dvl);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  ros::Publisher dvl_pub = nh.advertise<hrov_msgs::Dvl>("hrov/sensors/dvl", 10);
  ros::Publisher alt_pub = nh.advertise<sensor_msgs::Range>("hrov/sensors/altimeter", 10);
  ros::Publisher rep_pub = nh.advertise<hrov_msgs::DvlReport>("hrov/sensors/dvl_report", 10);
  auto& parser = dvl->parser();
  parser.on_velocity = [&](const hrov_ardusub::DvlVelocity& v) {
    // Stamp: reception minus the device's own validity-to-transmission latency (its clock need
    // not be synchronised with ours).
    ros::Time stamp = ros::Time::now();
    const double lat = (v.time_of_transmission_us - v.time_of_validity_us) * 1e-6;
    if (v.time_of_validity_us > 0 && lat >= 0 && lat < 1.0) stamp -= ros::Duration(lat);
    hrov_msgs::Dvl m;
    m.header.stamp = stamp;
    m.header.frame_id = frames.base_frd;
    m.u = v.vx;
    m.v = v.vy;
    m.w = v.vz;
    m.altitude = v.altitude;
    m.valid = v.valid;
    dvl_pub.publish(m);
    sensor_msgs::Range r;
    r.header.stamp = stamp;
    r.header.frame_id = frames.base;
    r.radiation_type = sensor_msgs::Range::ULTRASOUND;
    r.field_of_view = 0.79f;  // the A50's beams are 22.5 deg off its axis
    r.min_range = 0.05f;
    r.max_range = 50.0f;
    r.range =
        std::isfinite(v.altitude) ? float(v.altitude) : std::numeric_limits<float>::infinity();
    alt_pub.publish(r);
    hrov_msgs::DvlReport rep;
    rep.header = m.header;
    rep.vx = v.vx;
    rep.vy = v.vy;
    rep.vz = v.vz;
    rep.fom = v.fom;
    for (int i = 0; i < 9; ++i) rep.covariance[i] = v.covariance[i];
    rep.altitude = v.altitude;
    rep.valid = v.valid;
    rep.status = v.status;
    rep_pub.publish(rep);
  };
  parser.on_response = [](const hrov_ardusub::DvlResponse& r) {
    if (r.success)
      ROS_INFO("dvl: %s done", r.response_to.c_str());
    else
      ROS_ERROR("dvl: %s failed: %s", r.response_to.c_str(), r.error_message.c_str());
  };
  parser.on_malformed = [](const std::string& line, const std::string& why) {
    ROS_WARN_THROTTLE(5.0, "dvl: line dropped (%s): %.80s", why.c_str(), line.c_str());
  };
  auto command = [&](const std::string& line, std_srvs::Trigger::Response& res) {
    res.success = dvl->send(line);
    res.message = res.success ? "sent; the DVL's answer is logged" : "not connected to the DVL";
    return true;
  };
  ros::ServiceServer reset_srv =
      pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
          "reset_dead_reckoning",
          [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            return command(hrov_ardusub::dvlResetDeadReckoning(), res);
          });
  ros::ServiceServer gyro_srv =
      pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
          "calibrate_gyro", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            return command(hrov_ardusub::dvlCalibrateGyro(), res);
          });
  bool was = false;
  while (ros::ok()) {
    dvl->poll(20);
    if (dvl->connected() != was) {
      was = dvl->connected();
      if (was)
        ROS_INFO("dvl: connected to %s:%d", host.c_str(), port);
      else
        ROS_WARN("dvl: connection to %s:%d lost; retrying with backoff", host.c_str(), port);
    }
    ros::spinOnce();
  }
  return 0;
}
