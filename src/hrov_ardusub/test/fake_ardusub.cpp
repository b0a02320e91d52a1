#include "fake_ardusub.h"

#include <chrono>

namespace hrov_ardusub {

double FakeArduSub::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

FakeArduSub::FakeArduSub(const std::string& url) {
  link_ = std::make_unique<MavlinkLink>(openTransport(parseMavlinkUrl(url)), 1,
                                        MAV_COMP_ID_AUTOPILOT1, 0);
  link_->setHandler([this](const mavlink_message_t& m) { handle(m); });
  // ArduSub's Heavy frame (Tools/autotest/default_params/sub-6dof.parm): SERVO1..8 = Motor1..8.
  params["SYSID_MYGCS"] = 255;
  for (int n = 1; n <= 8; ++n) {
    params["SERVO" + std::to_string(n) + "_FUNCTION"] = float(32 + n);
    params["MOT_" + std::to_string(n) + "_DIRECTION"] = 1;
  }
}

void FakeArduSub::paramValue(const std::string& name) {
  auto it = params.find(name);
  if (it == params.end()) return;  // ArduPilot does not answer unknown names
  mavlink_param_value_t v{};
  setParamName(v.param_id, name);
  v.param_value = it->second;
  v.param_type = MAV_PARAM_TYPE_INT8;
  v.param_count = uint16_t(params.size());
  v.param_index = uint16_t(std::distance(params.begin(), it));
  link_->send(&mavlink_msg_param_value_encode_status, v);
}

void FakeArduSub::handle(const mavlink_message_t& m) {
  switch (m.msgid) {
    case MAVLINK_MSG_ID_PARAM_REQUEST_READ: {
      mavlink_param_request_read_t q;
      mavlink_msg_param_request_read_decode(&m, &q);
      ++param_reads;
      paramValue(paramName(q.param_id));
      break;
    }
    case MAVLINK_MSG_ID_PARAM_SET: {
      mavlink_param_set_t s;
      mavlink_msg_param_set_decode(&m, &s);
      ++param_sets;
      const std::string name = paramName(s.param_id);
      if (!refuse_set.count(name) && params.count(name)) params[name] = s.param_value;
      paramValue(name);
      break;
    }
    case MAVLINK_MSG_ID_COMMAND_LONG: {
      mavlink_command_long_t c;
      mavlink_msg_command_long_decode(&m, &c);
      uint8_t result = MAV_RESULT_ACCEPTED;
      if (c.command == MAV_CMD_COMPONENT_ARM_DISARM)
        armed = c.param1 > 0.5f;
      else if (c.command == MAV_CMD_SET_MESSAGE_INTERVAL)
        intervals_us[uint32_t(c.param1)] = c.param2;
      else if (c.command == MAV_CMD_DO_SET_MODE) {
        // ArduPilot: param1 carries MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, param2 the custom mode.
        ++mode_requests;
        if (refuse_mode_change || !(uint32_t(c.param1) & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED))
          result = MAV_RESULT_FAILED;
        else
          custom_mode = uint32_t(c.param2);
      } else
        result = MAV_RESULT_UNSUPPORTED;
      if (!ack_commands) break;
      mavlink_command_ack_t a{};
      a.command = c.command;
      a.result = result;
      a.target_system = m.sysid;
      a.target_component = m.compid;
      link_->send(&mavlink_msg_command_ack_encode_status, a);
      break;
    }
    case MAVLINK_MSG_ID_MANUAL_CONTROL: {
      mavlink_manual_control_t mc;
      mavlink_msg_manual_control_decode(&m, &mc);
      if (m.sysid != uint8_t(params["SYSID_MYGCS"])) break;
      manual.push_back({m.sysid, mc.x, mc.y, mc.z, mc.r, armed});
      break;
    }
    case MAVLINK_MSG_ID_RC_CHANNELS_OVERRIDE: {
      mavlink_rc_channels_override_t o;
      mavlink_msg_rc_channels_override_decode(&m, &o);
      if (m.sysid != uint8_t(params["SYSID_MYGCS"])) break;  // ArduPilot ignores other GCSs
      Override r{
          now(),
          m.sysid,
          {{o.chan1_raw, o.chan2_raw, o.chan3_raw, o.chan4_raw, o.chan5_raw, o.chan6_raw,
            o.chan7_raw, o.chan8_raw, o.chan9_raw, o.chan10_raw, o.chan11_raw, o.chan12_raw,
            o.chan13_raw, o.chan14_raw, o.chan15_raw, o.chan16_raw, o.chan17_raw, o.chan18_raw}},
          true,
          armed};
      for (int n = 1; n <= 8; ++n) {
        const float fn = params["SERVO" + std::to_string(n) + "_FUNCTION"];
        r.passthrough = r.passthrough && (fn == 1.0f || (fn >= 51.0f && fn <= 66.0f));
      }
      overrides.push_back(r);
      break;
    }
    default:
      break;
  }
}

void FakeArduSub::spinOnce(int timeout_ms) {
  link_->poll(timeout_ms);
  const double t = now();
  if (heartbeat_enabled && t - last_heartbeat >= 1.0) {
    mavlink_heartbeat_t hb{};
    hb.type = MAV_TYPE_SUBMARINE;
    hb.autopilot = MAV_AUTOPILOT_ARDUPILOTMEGA;
    hb.base_mode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (armed ? MAV_MODE_FLAG_SAFETY_ARMED : 0);
    hb.custom_mode = custom_mode;
    hb.system_status = armed ? MAV_STATE_ACTIVE : MAV_STATE_STANDBY;
    link_->send(&mavlink_msg_heartbeat_encode_status, hb);
    last_heartbeat = t;
  }
}

void FakeArduSub::sendAttitude(uint32_t boot_ms, float roll, float pitch, float yaw, float p,
                               float q, float r) {
  mavlink_attitude_t a{};
  a.time_boot_ms = boot_ms;
  a.roll = roll;
  a.pitch = pitch;
  a.yaw = yaw;
  a.rollspeed = p;
  a.pitchspeed = q;
  a.yawspeed = r;
  link_->send(&mavlink_msg_attitude_encode_status, a);
}

void FakeArduSub::sendPressure2(uint32_t boot_ms, float press_abs_hpa) {
  mavlink_scaled_pressure2_t s{};
  s.time_boot_ms = boot_ms;
  s.press_abs = press_abs_hpa;
  s.temperature = 1500;
  link_->send(&mavlink_msg_scaled_pressure2_encode_status, s);
}

}  // namespace hrov_ardusub
