// Reading the acoustic gateways' parameters (config/acoustic.yaml and its variants) through
// hrov::ParamLoader: every key validated (field, value, bound), unknown keys refused. The
// nodelets and the config_files_test share these functions.
#pragma once

#include <string>
#include <vector>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_comms/gateway.h"
#include "hrov_comms/modem.h"

namespace hrov_comms {

// modem/*: the S2C pair of the emulator (section 4.1).
ModemConfig readModemConfig(hrov::ParamLoader& p, const std::string& prefix = "modem/");
// key_file, create_key_if_missing, schema_file, codebook_file, mac_bits, geo/*.
SharedOptions readSharedOptions(hrov::ParamLoader& p);

struct VehicleRosOptions {
  VehicleOptions core;
  std::string obstacle_distance_topic = "hrov/sonar/closest_distance";
  std::string obstacle_distance_type = "std_msgs/Float64";
  std::string image_request_topic = "hrov/comms/image_request";
  std::string sonar_topic = "hrov/sonar/display";
  std::string camera_topic = "hrov/camera/image";
};
VehicleRosOptions readVehicleOptions(hrov::ParamLoader& p, const std::string& prefix = "vehicle/");

struct TopsideRosOptions {
  TopsideOptions core;
  std::string sonar_image_topic = "topside/sonar/image";
  std::string camera_image_topic = "topside/camera/image";
};
TopsideRosOptions readTopsideOptions(hrov::ParamLoader& p, const std::string& prefix = "topside/");

// Everything a gateway configuration file holds (acoustic.yaml): what all three nodelets read,
// each using its part, so that the same file loads into each of them.
struct GatewayFileOptions {
  ModemConfig modem;
  SharedOptions shared;
  VehicleRosOptions vehicle;
  TopsideRosOptions topside;
  int at_server_port = -1;  // AcousticLinkNodelet: >= 0 serves the topside modem over TCP
  hrov::FrameIds frames;
};
GatewayFileOptions readGatewayFile(hrov::ParamLoader& p);

// The TCP gateway nodelets' own parameters (gateway_nodelets.cpp).
struct TcpGatewayOptions {
  std::string modem_host = "127.0.0.1";
  int modem_port = 0;  // required
  double tick_rate_hz = 20.0;
  bool post_position = true;
  double position_rate_hz = 2.0;
  std::string position_topic = "hrov/nav/state";     // vehicle, without lockstep
  std::string ship_topic = "topside/ship/position";  // topside
  std::vector<double> ship_ned;                      // topside, optional [n, e, d]
};
// side: "vehicle" or "topside" (which of position_topic / ship_topic, ship_ned it reads).
TcpGatewayOptions readTcpGatewayOptions(hrov::ParamLoader& p, const std::string& side);

// WiredLinkNodelet (wired_link_nodelet.cpp; hrov_bringup/config/wired_link.yaml).
struct WiredLinkOptions {
  struct Pair {
    std::string from, to, type;
    bool downlink = false;  // operator -> vehicle (acknowledged in lockstep)
    bool latched = false;
    double throttle_s = 0;  // minimum period at the destination, 0 = none
  };
  std::vector<Pair> pairs;
  bool always_connected = false;
  std::string tick_topic;  // "" = off
};
// `types` are the relayable message types.
WiredLinkOptions readWiredLinkOptions(hrov::ParamLoader& p, const std::vector<std::string>& types);

}  // namespace hrov_comms
