// Plain data of the acoustic gateways (ROS-free): what the vehicle and topside gateways take in
// and give out. Each struct mirrors the hrov_msgs / std_msgs / sensor_msgs message the ROS layer
// converts it from or to (src/ros/msg_conversion.h), with only the fields the gateways use.
// Times are seconds (simulation time); the ROS layer turns them into ros::Time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace hrov_comms {

// Values of hrov_msgs constants the gateways use (the conversion test checks they agree).
namespace mode {
constexpr uint8_t kAuvUnt = 1, kRovUnt = 2, kAuvT = 3, kRovT = 4;  // OperationalMode
}
namespace alert_type {
constexpr uint8_t kOther = 0, kTetherForce = 1, kObstacleEmergency = 2, kProximity = 3;  // Alert
}
namespace task {
constexpr uint8_t kTypeNone = 0, kTypeWaypoint = 1, kTypePath = 2;  // TaskStatus.TYPE_*
constexpr uint8_t kStateRunning = 1;                                // TaskStatus.STATE_RUNNING
}  // namespace task
namespace image_source {
constexpr uint8_t kSonar = 0, kCamera = 1;  // ImageRequest.SONAR / CAMERA
}
namespace link_event {
constexpr uint8_t kSent = 0, kReceived = 1, kRejected = 2, kDelivered = 3,
                  kFailed = 4;  // LinkStats
}
constexpr uint8_t kSourceJoystick = 2;  // References.SOURCE_JOYSTICK

struct NavData {  // hrov_msgs/NavState (map_ned)
  double stamp = 0;
  double north = 0, east = 0, depth = 0, altitude = 0;
  double roll = 0, pitch = 0, yaw = 0;  // rad
  double u = 0, v = 0, w = 0;           // m/s, body
  double r = 0;                         // rad/s
};

struct ModeData {  // hrov_msgs/OperationalMode
  double stamp = 0;
  uint8_t mode = 0;
  std::string name;
  bool stopped = false;
  uint32_t pending_alert = 0;
  uint8_t dof_mask = 0;
};

struct TaskData {  // hrov_msgs/TaskStatus
  double stamp = 0;
  uint8_t type = 0, state = 0;
  std::string name;
  uint32_t section = 0, sections = 0;
  double target_north = 0, target_east = 0, target_depth = 0;
  double distance_to_target = 0, cross_track_error = 0, along_track_error = 0;
};

struct AlertData {  // hrov_msgs/Alert
  double stamp = 0;
  uint32_t id = 0;
  uint8_t type = 0;
  std::string text;
  std::vector<std::string> options;
  bool stops_vehicle = false;
  double value = 0;
};

struct AlertAnswer {  // hrov_msgs/AlertResponse
  double stamp = 0;
  uint32_t alert_id = 0;
  std::string option;
};

struct ModeRequestData {  // hrov_msgs/ModeRequest
  double stamp = 0;
  uint32_t request_id = 0;
  uint8_t mode = 0, dof_mask = 0;
};

struct ModeConfirmationData {  // hrov_msgs/ModeConfirmation
  double stamp = 0;
  uint32_t request_id = 0;
  bool accepted = false;
  uint8_t mode = 0;
  std::string reason;
};

// hrov_msgs/References of the joystick. The fields are those of the message: surge, sway, heave
// and yaw_rate are body (FRD) rates, depth and yaw are map_ned coordinates; the ROS layer stamps
// the header with the map_ned frame (see msg_conversion.h).
struct RefsData {
  double stamp = 0;
  uint8_t source = 0;
  double source_stamp = 0;
  double surge = 0, sway = 0, heave = 0, depth = 0, yaw = 0, yaw_rate = 0;
  bool surge_valid = false, sway_valid = false, heave_valid = false, depth_valid = false,
       yaw_valid = false, yaw_rate_valid = false;
};

struct WaypointData {  // hrov_msgs/Waypoint (map_ned)
  double stamp = 0;
  std::string name;
  double north = 0, east = 0, depth = 0, speed = 0, radius = 0;
};

struct MissionData {  // hrov_msgs/Mission
  double stamp = 0;
  std::string name, text;
};

struct ImageRequestData {  // hrov_msgs/ImageRequest
  uint8_t source = 0;
  double compression_ratio = 0;
  bool roi_enabled = false;
  uint16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  uint8_t roi_shift = 0;
};

struct LinkStatsData {  // hrov_msgs/LinkStats
  double stamp = 0;
  uint8_t direction = 0, event = 0;
  bool instant = false;
  uint32_t sequence = 0, frame_bytes = 0, body_bits = 0, budget_bytes = 0, packets = 0;
  std::vector<std::string> groups;
  std::vector<uint32_t> group_bits;
  std::string reason;
  double airtime_s = 0;
};

struct LinkImageData {  // hrov_msgs/LinkImage: a compressed image as it arrived
  double stamp = 0;
  uint8_t kind = 0;  // 0 sonar (VQ), 1 camera (DEBT)
  uint32_t bits = 0;
  std::vector<uint8_t> data;
  uint32_t sequence = 0;
  uint16_t ratio = 0;
  bool roi = false;
};

// sensor_msgs/Image, without a copy of the pixels: `data` points into the buffer that `owner`
// keeps alive (the received message).
struct ImageData {
  double stamp = 0;
  std::string frame_id;
  uint32_t width = 0, height = 0, step = 0;
  std::string encoding;  // bgr8, rgb8 or mono8
  const uint8_t* data = nullptr;
  size_t size = 0;
  std::shared_ptr<const void> owner;
};

// A decoded image to publish (sensor_msgs/Image, own pixels).
struct DecodedImage {
  double stamp = 0;
  uint8_t kind = 0;  // 0 sonar, 1 camera: the topic
  uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  std::vector<uint8_t> data;
};

struct ShipPosition {  // geometry_msgs/PointStamped in map_ned
  double stamp = 0;
  double north = 0, east = 0;
};

// One-field outputs, each with its topic.
struct TaskCommand {  // std_msgs/String on hrov/control/task_command
  std::string data;
};
struct AvoidanceEnable {  // std_msgs/Bool on hrov/avoidance/enable (latched)
  bool data = false;
};
struct ControlError {  // std_msgs/String on topside/control/errors
  std::string data;
};
struct ObstacleDistance {  // std_msgs/Float64 on topside/obstacle_distance
  double data = 0;
};
struct FaultDetectionData {  // hrov_msgs/FaultDetection on hrov/faults/detections
  double stamp = 0;
  std::string kind, target;
  bool active = false;
  double confidence = 0, value = 0, bound = 0;
  std::string response, detail;
};

// One thing a gateway step gives out. The ROS layer publishes the outputs in order (the
// order of the step, so that every subscriber sees what the former ROS-only gateway gave).
using Output = std::variant<LinkStatsData, WaypointData, MissionData, TaskCommand, RefsData,
                            ModeRequestData, ModeConfirmationData, AlertAnswer, ShipPosition,
                            AvoidanceEnable, NavData, ModeData, AlertData, TaskData, ControlError,
                            ObstacleDistance, LinkImageData, DecodedImage, FaultDetectionData>;

// Log lines of a step (the ROS layer prints them; throttling is done by the core, on the
// step's time).
struct LogLine {
  enum Level : uint8_t { kDebug, kInfo, kWarn, kError };
  Level level = kInfo;
  std::string text;
};

struct StepOutput {
  std::vector<Output> outputs;
  std::vector<LogLine> logs;
};

}  // namespace hrov_comms
