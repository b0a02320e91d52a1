// The acoustic virtual tether in the simulation (thesis ch. 4, 7.2, 7.3.2): one nodelet in the
// vehicle manager owns the modem emulator (both S2C ends), the vehicle gateway and (by default)
// the topside gateway. It steps on every simulator tick (/sim/ground_truth), in that one thread:
// gateways read their buffered inputs, emit frames, the emulator advances to the tick time,
// received frames are decoded and published, then the tick is acknowledged as lockstep
// participant ~lockstep_participant (default `acoustic`) -- so a run repeats exactly.
//
// With at_server_port >= 0 the topside end is served over TCP (AT command subset, 127.0.0.1)
// instead, for a topside gateway on another ROS master (TopsideGatewayNodelet).
//
// The link as a fault kind (issue 19): a mark of an injected `{kind: loss, target: link}` on
// sim/faults (hrov_sim/faults.h; from the scenario's `faults:` or sim/faults/inject) raises
// the emulator's loss rate over the fault's interval (AcousticChannel::addLossWindow). It takes
// effect from the tick the mark is published on: arrivals decided between the fault's start and
// that tick (less than one simulator tick) keep the configured rate.
//
// Parameters (private, validated, unknown keys refused; see config/acoustic.yaml and
// gateway_params.h): modem/*, key_file, create_key_if_missing, schema_file, codebook_file,
// mac_bits, geo/*, vehicle/*, topside/*, at_server_port, the frame ids of hrov::FrameIds,
// lockstep_participant.
#include <geometry_msgs/PointStamped.h>
#include <hrov_msgs/FaultEvent.h>
#include <hrov_msgs/NavState.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <limits>

#include "acoustic_gateways.h"
#include "gateway_params.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_comms/at_modem.h"

namespace hrov_comms {

class AcousticLinkNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      hrov::ParamLoader p(pnh, "hrov_comms/AcousticLinkNodelet");
      const GatewayFileOptions o = readGatewayFile(p);
      lockstep_.init(nh, p, "acoustic");
      p.allow("at_server_port_bound");  // written back by this nodelet (a respawn reads it)
      p.finish();
      channel_ = std::make_shared<AcousticChannel>(o.modem);
      top_modem_ = std::make_unique<EmulatedModem>(channel_, 0);
      veh_modem_ = std::make_unique<EmulatedModem>(channel_, 1);
      std::vector<LogLine> logs;
      shared_ = std::make_shared<GatewayShared>(GatewayShared::load(o.shared, &logs));
      printLogs(logs);
      vehicle_ = std::make_unique<VehicleGatewayRos>(nh, o.vehicle, o.frames, shared_, *veh_modem_);
      if (o.at_server_port >= 0) {
        server_ = std::make_unique<AtModemServer>(*top_modem_, o.at_server_port);
        NODELET_INFO("acoustic: topside modem served on 127.0.0.1:%d (AT commands)",
                     server_->port());
        pnh.setParam("at_server_port_bound", server_->port());
      } else {
        topside_ =
            std::make_unique<TopsideGatewayRos>(nh, o.topside, o.frames, shared_, *top_modem_);
      }
      const ModemConfig& mc = o.modem;
      NODELET_INFO(
          "acoustic: S2C emulator (burst %.0f bit/s, instant %.0f bit/s, loss %.3f, BER %.1e, "
          "range %.0f m, %zu blackouts)",
          mc.burst_bit_rate, mc.instant_bit_rate, mc.packet_loss, mc.bit_error_rate, mc.max_range_m,
          mc.blackouts.size());
    } catch (const std::exception& e) {
      NODELET_FATAL("acoustic: %s", e.what());
      throw std::runtime_error(std::string("acoustic: ") + e.what());
    }
    ship_sub_ = nh.subscribe("sim/ship", 1, &AcousticLinkNodelet::onShip, this);
    fault_sub_ = nh.subscribe("sim/faults", 20, &AcousticLinkNodelet::onFault, this);
    tick_sub_ = nh.subscribe("sim/ground_truth", 10, &AcousticLinkNodelet::onTick, this,
                             ros::TransportHints().tcpNoDelay());
  }

  void onShip(const geometry_msgs::PointStamped::ConstPtr& s) {
    std::lock_guard<std::mutex> lk(mu_);
    ship_ = {s->point.x, s->point.y, s->point.z};
    if (topside_) topside_->setShip(ship_);
  }

  void onFault(const hrov_msgs::FaultEvent::ConstPtr& f) {
    if (f->event != "start" || f->target != "link" || f->kind != "loss") return;
    const double end =
        f->permanent ? std::numeric_limits<double>::infinity() : f->start_s + f->duration_s;
    const double p = f->probability > 0 ? f->probability : 1.0;
    std::lock_guard<std::mutex> lk(mu_);
    try {
      channel_->addLossWindow(f->start_s, end, p);
      NODELET_WARN("acoustic: link fault: loss rate %.3f from %.2f s %s", p, f->start_s,
                   f->permanent ? "on (permanent)" : ("to " + std::to_string(end) + " s").c_str());
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR("acoustic: link fault ignored: %s", e.what());
    }
  }

  void onTick(const hrov_msgs::NavState::ConstPtr& gt) {
    std::lock_guard<std::mutex> lk(mu_);
    const double now = gt->header.stamp.toSec();
    try {
      channel_->setPositions(ship_, {gt->north, gt->east, gt->depth});
      // each tick polls its modem (which advances the shared emulator to `now`), publishes
      // what arrived, then queues the frames that are due
      if (topside_) topside_->tick(now);
      vehicle_->tick(now);
      if (server_) server_->service(now);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "acoustic: %s", e.what());
    }
    lockstep_.ack(gt->header.stamp);
  }

  std::mutex mu_;
  std::shared_ptr<AcousticChannel> channel_;
  std::unique_ptr<EmulatedModem> top_modem_, veh_modem_;
  std::shared_ptr<GatewayShared> shared_;
  std::unique_ptr<VehicleGatewayRos> vehicle_;
  std::unique_ptr<TopsideGatewayRos> topside_;
  std::unique_ptr<AtModemServer> server_;
  Vec3 ship_;
  hrov::LockstepParticipant lockstep_;
  ros::Subscriber ship_sub_, tick_sub_, fault_sub_;
};

}  // namespace hrov_comms

PLUGINLIB_EXPORT_CLASS(hrov_comms::AcousticLinkNodelet, nodelet::Nodelet)
