// The gateway policies on the ROS-free cores (hrov_comms/gateway.h), end to end over the
// emulated S2C pair: no ROS, no master. Each test drives both gateways as the simulation's
// AcousticLinkNodelet does (topside tick, then vehicle tick, every 50 ms).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "hrov_common/angles.h"
#include "hrov_comms/crypto.h"
#include "hrov_comms/frame_schedule.h"
#include "hrov_comms/gateway.h"
#include "hrov_comms/image_fitter.h"

namespace hrov_comms {
namespace {

std::shared_ptr<GatewayShared> makeShared() {
  auto g = std::make_shared<GatewayShared>();
  g->schema = std::make_shared<Schema>(Schema::loadFile(HROV_COMMS_GATEWAY_SCHEMA_FILE));
  g->key = generateKey();
  g->codebook = std::make_shared<vq::Codebook>(vq::Codebook::load(HROV_COMMS_VQ_CODEBOOK_FILE));
  g->mask = std::make_shared<vq::FanMask>();
  g->frame.codebook_id = g->codebook->id();
  return g;
}

template <class T>
std::vector<T> all(const std::vector<Output>& outs) {
  std::vector<T> v;
  for (const Output& o : outs)
    if (auto* p = std::get_if<T>(&o)) v.push_back(*p);
  return v;
}

// Both ends of the link and the water between them; everything each gateway gave out is kept.
struct Link {
  std::shared_ptr<AcousticChannel> channel = std::make_shared<AcousticChannel>();
  EmulatedModem top_modem{channel, 0}, veh_modem{channel, 1};
  std::shared_ptr<GatewayShared> shared = makeShared();
  VehicleGateway vehicle;
  TopsideGateway topside;
  std::vector<Output> from_vehicle, from_topside;
  std::vector<LogLine> vehicle_logs, topside_logs;
  double now = 0;

  explicit Link(VehicleOptions vo = {}, TopsideOptions to = {})
      : vehicle(shared, veh_modem, vo), topside(shared, top_modem, to) {
    channel->setPositions({0, 0, 0}, {100, 0, 5});
  }
  // Steps to time t (inclusive) at 20 Hz; `each` runs before every step.
  void runTo(double t, const std::function<void()>& each = {}) {
    while (now + 0.05 <= t + 1e-9) {
      now += 0.05;
      if (each) each();
      StepOutput a = topside.tick(now);
      from_topside.insert(from_topside.end(), a.outputs.begin(), a.outputs.end());
      topside_logs.insert(topside_logs.end(), a.logs.begin(), a.logs.end());
      StepOutput b = vehicle.tick(now);
      from_vehicle.insert(from_vehicle.end(), b.outputs.begin(), b.outputs.end());
      vehicle_logs.insert(vehicle_logs.end(), b.logs.begin(), b.logs.end());
    }
  }
};

ModeData modeOf(uint8_t m, uint32_t pending = 0, uint8_t mask = 0) {
  ModeData d;
  d.mode = m;
  d.pending_alert = pending;
  d.dof_mask = mask;
  return d;
}

// A sonar fan: dim speckle everywhere and a few bright echoes.
cv::Mat speckledFan() {
  cv::Mat fan(504, 600, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(fan, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(56));
  for (int i = 0; i < 6; ++i)
    cv::circle(fan, cv::Point(100 + 70 * i, 150 + 40 * i), 12, cv::Scalar(255, 230, 200),
               cv::FILLED);
  return fan;
}

NavData someNav() {
  NavData n;
  n.north = 12.345;
  n.east = -6.789;
  n.depth = 7.25;
  n.altitude = 3.5;
  n.roll = 0.05;
  n.pitch = -0.1;
  n.yaw = 2.0;
  n.u = 0.3;
  n.v = -0.1;
  n.w = 0.05;
  n.r = 0.2;
  return n;
}

// Table A.3: the vehicle's state arrives at the topside within each field's scale division,
// angles sent in degrees and given back in radians; the obstacle distance with it.
// Link silence (issue 19): untethered, no operator frame for link_silence_s is a link_silent
// fault (one detection when it starts, one cleared when frames are heard again); the topside
// frames every 3 s keep it quiet on a healthy link; tethered, the acoustic link is not the
// vehicle's link and a dead one is no fault.
TEST(GatewayLinkSilence, SilentUnderLossAndBackAfter) {
  // The topside's frame carries at least the support ship's position (no frame without a field).
  Link l;
  l.topside.setShip({0, 0, 0});
  l.vehicle.onMode(modeOf(mode::kAuvUnt));
  l.vehicle.onNav(someNav());
  l.runTo(60.0);
  EXPECT_TRUE(all<FaultDetectionData>(l.from_vehicle).empty());
  EXPECT_FALSE(l.vehicle.linkSilent());
  // every packet lost from 60 to 100 s
  l.channel->addLossWindow(60.0, 100.0, 1.0);
  l.runTo(130.0);
  const auto d = all<FaultDetectionData>(l.from_vehicle);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].kind, "link_silent");
  EXPECT_EQ(d[0].target, "acoustic");
  EXPECT_TRUE(d[0].active);
  EXPECT_DOUBLE_EQ(d[0].bound, 15.0);
  EXPECT_GT(d[0].value, 15.0);
  // the last frame heard came at most one topside period (3 s) before the loss started
  EXPECT_GE(d[0].stamp, 60.0 + 15.0 - 3.0 - 1e-6);
  EXPECT_LE(d[0].stamp, 60.0 + 15.0 + 0.1);
  EXPECT_FALSE(d[1].active);
  // heard again with the first frame after the loss ends (within a period and its air time)
  EXPECT_GT(d[1].stamp, 100.0);
  EXPECT_LE(d[1].stamp, 100.0 + 3.0 + 2.0);
  EXPECT_FALSE(l.vehicle.linkSilent());
  // tethered: the same loss is no fault
  Link t;
  t.topside.setShip({0, 0, 0});
  t.vehicle.onMode(modeOf(mode::kAuvT));
  t.vehicle.onNav(someNav());
  t.channel->addLossWindow(0.0, 100.0, 1.0);
  t.runTo(60.0);
  EXPECT_TRUE(all<FaultDetectionData>(t.from_vehicle).empty());
}

TEST(GatewayLinkSilence, BoundIsChecked) {
  auto shared = makeShared();
  auto channel = std::make_shared<AcousticChannel>();
  EmulatedModem modem(channel, 1);
  VehicleOptions o;
  o.link_silence_s = 0.0;
  EXPECT_THROW(VehicleGateway(shared, modem, o), std::invalid_argument);
  o.link_silence_s = 7200.0;
  EXPECT_THROW(VehicleGateway(shared, modem, o), std::invalid_argument);
}

TEST(GatewayMapping, VehicleStateTableA3) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kAuvUnt));
  l.vehicle.onNav(someNav());
  l.vehicle.onObstacle(0.0, 17.5);
  l.runTo(6.0, [&] { l.vehicle.onObstacle(l.now, 17.5); });
  const auto navs = all<NavData>(l.from_topside);
  ASSERT_FALSE(navs.empty());
  const NavData& n = navs.back();
  const NavData e = someNav();
  EXPECT_NEAR(n.north, e.north, 0.001);
  EXPECT_NEAR(n.east, e.east, 0.0001);
  EXPECT_NEAR(n.depth, e.depth, 0.001);
  EXPECT_NEAR(n.altitude, e.altitude, 0.001);
  EXPECT_NEAR(n.roll, e.roll, 0.01 * hrov::kDegToRad);
  EXPECT_NEAR(n.pitch, e.pitch, 0.01 * hrov::kDegToRad);
  EXPECT_NEAR(n.yaw, e.yaw, 0.001 * hrov::kDegToRad);
  EXPECT_NEAR(n.r, e.r, 0.01 * hrov::kDegToRad);
  EXPECT_NEAR(n.u, e.u, 0.001);
  EXPECT_NEAR(n.v, e.v, 0.001);
  EXPECT_NEAR(n.w, e.w, 0.001);
  const auto dist = all<ObstacleDistance>(l.from_topside);
  ASSERT_FALSE(dist.empty());
  EXPECT_NEAR(dist.back().data, 17.5, 0.01);
  const auto modes = all<ModeData>(l.from_topside);
  ASSERT_FALSE(modes.empty());
  EXPECT_EQ(modes.back().mode, mode::kAuvUnt);
  EXPECT_EQ(modes.back().name, "AUV-UNT");
  // a state frame without a recent distance means none: +inf
  Link k;
  k.vehicle.onMode(modeOf(mode::kAuvUnt));
  k.vehicle.onNav(someNav());
  k.runTo(6.0);
  ASSERT_FALSE(all<ObstacleDistance>(k.from_topside).empty());
  EXPECT_TRUE(std::isinf(all<ObstacleDistance>(k.from_topside).back().data));
}

// Tethered the cable carries the /topside topics: the topside gateway gives no state.
TEST(GatewayMapping, TetheredVehicleStateIsNotRepublished) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kAuvT));
  l.vehicle.onNav(someNav());
  l.runTo(9.0);
  EXPECT_FALSE(all<LinkStatsData>(l.from_topside).empty());
  EXPECT_TRUE(all<NavData>(l.from_topside).empty());
  EXPECT_TRUE(all<ModeData>(l.from_topside).empty());
}

// Table A.2: the console's joystick references reach the vehicle (yaw rate and yaw in degrees
// on the link), with their validity mask, stamped as joystick references.
TEST(GatewayMapping, JoystickTableA2) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kRovUnt));
  l.vehicle.onNav(someNav());
  RefsData r;
  r.surge = 0.3;
  r.surge_valid = true;
  r.yaw_rate = 0.15;
  r.yaw_rate_valid = true;
  r.depth = 4.0;
  r.depth_valid = true;
  r.sway = 0.4;  // not valid: sent as 0
  l.runTo(4.0, [&] { l.topside.onJoystick(r, l.now); });
  const auto refs = all<RefsData>(l.from_vehicle);
  ASSERT_FALSE(refs.empty());
  const RefsData& v = refs.front();
  EXPECT_EQ(v.source, kSourceJoystick);
  EXPECT_NEAR(v.surge, 0.3, 0.001);
  EXPECT_EQ(v.sway, 0.0);
  EXPECT_NEAR(v.yaw_rate, 0.15, 0.01 * hrov::kDegToRad);
  EXPECT_NEAR(v.depth, 4.0, 0.001);
  EXPECT_TRUE(v.surge_valid && v.yaw_rate_valid && v.depth_valid);
  EXPECT_FALSE(v.sway_valid || v.heave_valid || v.yaw_valid);
  EXPECT_EQ(joystickValidMask(v), 1 | 8 | 32);
}

// Section 7.3.2: the last references re-published at 10 Hz; none received for 5 s: stop
// re-publishing (the references selection then stops the vehicle), said once.
TEST(GatewayJoystick, RepublishAt10HzAndTimeout) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kRovUnt));
  l.vehicle.onNav(someNav());
  RefsData r;
  r.surge = 0.2;
  r.surge_valid = true;
  // joystick held until t = 2 s: the topside's frame at 1.5 s carries it, none after
  l.runTo(2.0, [&] { l.topside.onJoystick(r, l.now); });
  l.runTo(12.0);
  std::vector<double> times;
  for (const RefsData& x : all<RefsData>(l.from_vehicle)) times.push_back(x.stamp);
  ASSERT_GE(times.size(), 40u);
  for (size_t i = 1; i < times.size(); ++i) EXPECT_NEAR(times[i] - times[i - 1], 0.1, 1e-6) << i;
  // the last one no later than joystick_timeout_s after the frame arrived
  const double first = times.front();
  EXPECT_LE(times.back() - first, 5.0 + 1e-6);
  EXPECT_GE(times.back() - first, 4.9 - 1e-6);
  int stop_logs = 0;
  for (const LogLine& g : l.vehicle_logs)
    if (g.text.find("stopped re-publishing") != std::string::npos) ++stop_logs;
  EXPECT_EQ(stop_logs, 1);
  // not in plain AUV-UNT (no DOF mask): the mission drives
  Link a;
  a.vehicle.onMode(modeOf(mode::kAuvUnt));
  a.vehicle.onNav(someNav());
  a.runTo(4.0, [&] { a.topside.onJoystick(r, a.now); });
  EXPECT_TRUE(all<RefsData>(a.from_vehicle).empty());
}

// Table A.3 task flag: 1 in two frames once the task the link carried runs; 0 in two frames
// when the controller rejects it; the topside publishes the task state only once associated.
TEST(GatewayTaskFlag, RunningThenRejected) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kAuvUnt));
  l.vehicle.onNav(someNav());
  WaypointData w;
  w.name = "wp_a";
  w.north = 20;
  w.east = 5;
  w.depth = 3;
  w.speed = 0.5;
  w.radius = 1;
  l.topside.onWaypoint(w);
  l.runTo(4.0);
  const auto wps = all<WaypointData>(l.from_vehicle);
  ASSERT_EQ(wps.size(), 1u);
  EXPECT_EQ(wps[0].name, "acoustic_wp_1");
  EXPECT_NEAR(wps[0].north, 20, 0.001);
  EXPECT_NEAR(wps[0].east, 5, 0.0001);
  EXPECT_NEAR(wps[0].depth, 3, 0.001);
  EXPECT_EQ(l.vehicle.taskName(), "acoustic_wp_1");
  EXPECT_FALSE(l.vehicle.taskFlag().has_value());
  EXPECT_FALSE(l.topside.taskAssociated());
  TaskData t;
  t.name = "acoustic_wp_1";
  t.state = task::kStateRunning;
  t.type = task::kTypeWaypoint;
  l.vehicle.onTask(t);
  l.runTo(5.0);
  ASSERT_TRUE(l.vehicle.taskFlag().has_value());
  EXPECT_TRUE(*l.vehicle.taskFlag());
  l.runTo(12.0);
  EXPECT_TRUE(l.topside.taskAssociated());
  const auto tasks = all<TaskData>(l.from_topside);
  ASSERT_FALSE(tasks.empty());
  EXPECT_EQ(tasks.back().name, "wp_a");  // the operator's name for it
  EXPECT_EQ(tasks.back().type, task::kTypeWaypoint);
  // the frames that carried the flag: exactly two
  int flagged = 0;
  for (const LinkStatsData& s : all<LinkStatsData>(l.from_vehicle))
    if (s.event == link_event::kSent &&
        std::find(s.groups.begin(), s.groups.end(), "task_flag") != s.groups.end())
      ++flagged;
  EXPECT_EQ(flagged, 2);
  // rejected by the controller: the flag goes to 0 and the topside reports the error
  l.vehicle.onControlError("waypoint acoustic_wp_1 rejected: outside the area");
  l.runTo(20.0);
  ASSERT_TRUE(l.vehicle.taskFlag().has_value());
  EXPECT_FALSE(*l.vehicle.taskFlag());
  const auto errs = all<ControlError>(l.from_topside);
  ASSERT_FALSE(errs.empty());
  EXPECT_NE(errs.back().data.find("task 'wp_a' rejected"), std::string::npos);
  EXPECT_FALSE(l.topside.taskAssociated());
}

// A task run from the cable (tethered) is adopted, so it reports over the link afterwards.
TEST(GatewayTaskFlag, TetheredTaskIsAdopted) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kAuvT));
  l.vehicle.onNav(someNav());
  TaskData t;
  t.name = "survey";
  t.state = task::kStateRunning;
  l.vehicle.onTask(t);
  l.runTo(1.0);
  EXPECT_EQ(l.vehicle.taskName(), "survey");
  ASSERT_TRUE(l.vehicle.taskFlag().has_value());
  EXPECT_TRUE(*l.vehicle.taskFlag());
  l.runTo(7.0);
  EXPECT_TRUE(l.topside.taskAssociated()) << "the association is kept while tethered";
}

// The alert-answer policy.
TEST(GatewayAlert, AnswerOptionFromTheOneBitResponse) {
  AlertData a;
  a.options = {"switch_to_rov", "continue"};
  EXPECT_EQ(alertAnswerOption(a, true), "switch_to_rov");
  EXPECT_EQ(alertAnswerOption(a, false), "continue");
  a.options = {"acknowledge"};
  EXPECT_EQ(alertAnswerOption(a, true), "acknowledge");
  a.options = {"dismiss", "acknowledge"};
  EXPECT_EQ(alertAnswerOption(a, false), "dismiss");
  a.options = {"disconnect"};
  EXPECT_EQ(alertAnswerOption(a, false), "disconnect");
  a.options = {};
  EXPECT_EQ(alertAnswerOption(a, true), "");
  // The surface bit (issue 19) answers "surface" only where the alert offers it.
  a.options = {"switch_to_rov", "continue", "surface"};
  EXPECT_EQ(alertAnswerOption(a, false, true), "surface");
  EXPECT_EQ(alertAnswerOption(a, false, false), "continue");
  a.options = {"switch_to_rov", "continue"};
  EXPECT_EQ(alertAnswerOption(a, false, true), "continue");
}

// Issue 19: a fault alert that offers "surface" reaches the operator over the acoustic link
// with the surface option (the gateway's surface_offered bit), and the operator's "surface"
// comes back as the vehicle's answer to its own alert; an obstacle emergency still offers
// switch to ROV / continue only, and a "surface" answer to it is refused at the topside (sent
// as the Table's 0 it would read "continue"), nothing goes to the vehicle.
TEST(GatewayAlert, FaultAlertSurfaceRoundTrip) {
  for (const bool fault : {true, false}) {
    Link l;
    AlertData a;
    a.id = 9;
    a.type = fault ? alert_type::kOther : alert_type::kObstacleEmergency;
    a.stops_vehicle = true;
    a.options = fault ? std::vector<std::string>{"switch_to_rov", "continue", "surface"}
                      : std::vector<std::string>{"switch_to_rov", "continue"};
    l.vehicle.onAlert(a);
    l.vehicle.onMode(modeOf(mode::kAuvUnt, 9));
    l.vehicle.onNav(someNav());
    l.runTo(2.0);
    const auto alerts = all<AlertData>(l.from_topside);
    ASSERT_EQ(alerts.size(), 1u);
    const std::vector<std::string> offered =
        fault ? std::vector<std::string>{"switch_to_rov", "continue", "surface"}
              : std::vector<std::string>{"switch_to_rov", "continue"};
    EXPECT_EQ(alerts[0].options, offered);
    AlertAnswer ans;
    ans.alert_id = alerts[0].id;
    ans.option = "surface";
    l.topside.onAlertAnswer(ans);
    l.runTo(8.0);
    const auto answers = all<AlertAnswer>(l.from_vehicle);
    bool refused = false;
    for (const LogLine& g : l.topside_logs)
      refused |= g.text.find("answer 'surface' refused") != std::string::npos;
    if (fault) {
      ASSERT_EQ(answers.size(), 1u);
      EXPECT_EQ(answers[0].alert_id, 9u);
      EXPECT_EQ(answers[0].option, "surface");
      EXPECT_FALSE(refused);
    } else {
      EXPECT_TRUE(answers.empty());
      EXPECT_TRUE(refused);
    }
  }
}

// End to end: the vehicle's pending obstacle emergency goes out (instant message first), the
// topside raises it with a link id, the operator's answer comes back as the vehicle's answer
// to its own alert id; a tether-force alert is never answered from the bit.
TEST(GatewayAlert, EmergencyRoundTripAndTetherForceNeverAnswered) {
  for (const uint8_t type : {alert_type::kObstacleEmergency, alert_type::kTetherForce}) {
    Link l;
    AlertData a;
    a.id = 7;
    a.type = type;
    a.options = type == alert_type::kTetherForce
                    ? std::vector<std::string>{"disconnect", "dismiss"}
                    : std::vector<std::string>{"switch_to_rov", "continue"};
    l.vehicle.onAlert(a);
    l.vehicle.onMode(modeOf(mode::kAuvUnt, 7));
    l.vehicle.onNav(someNav());
    l.runTo(2.0);
    bool instant = false;
    for (const LinkStatsData& s : all<LinkStatsData>(l.from_vehicle))
      instant |= s.instant && s.event == link_event::kSent;
    EXPECT_TRUE(instant) << "a stopping alert goes as an instant message";
    const auto alerts = all<AlertData>(l.from_topside);
    ASSERT_EQ(alerts.size(), 1u);
    EXPECT_GE(alerts[0].id, 1u << 20);
    EXPECT_EQ(alerts[0].type, alert_type::kObstacleEmergency);  // the link has one emergency flag
    AlertAnswer ans;
    ans.alert_id = alerts[0].id;
    ans.option = "switch_to_rov";
    l.topside.onAlertAnswer(ans);
    l.runTo(8.0);
    const auto answers = all<AlertAnswer>(l.from_vehicle);
    if (type == alert_type::kTetherForce) {
      EXPECT_TRUE(answers.empty());
    } else {
      ASSERT_EQ(answers.size(), 1u);
      EXPECT_EQ(answers[0].alert_id, 7u);
      EXPECT_EQ(answers[0].option, "switch_to_rov");
    }
  }
}

// Mode requests: a valid one is passed on with a link id and confirmed back to the operator's
// request id; a forged mask is refused at the topside before anything goes on the air.
TEST(GatewayModeRequest, ConfirmationRoundTripAndRefusal) {
  Link l;
  l.vehicle.onMode(modeOf(mode::kAuvUnt));
  l.vehicle.onNav(someNav());
  ModeRequestData q;
  q.request_id = 42;
  q.mode = mode::kRovUnt;
  l.topside.onModeRequest(q);
  l.runTo(3.5);
  const auto reqs = all<ModeRequestData>(l.from_vehicle);
  ASSERT_EQ(reqs.size(), 1u);
  EXPECT_EQ(reqs[0].mode, mode::kRovUnt);
  ModeConfirmationData c;
  c.request_id = reqs[0].request_id;
  c.accepted = true;
  c.mode = mode::kRovUnt;
  l.vehicle.onConfirmation(c);
  l.runTo(9.0);
  const auto confs = all<ModeConfirmationData>(l.from_topside);
  ASSERT_EQ(confs.size(), 1u);
  EXPECT_EQ(confs[0].request_id, 42u);
  EXPECT_TRUE(confs[0].accepted);
  ModeRequestData bad;
  bad.request_id = 43;
  bad.mode = mode::kRovUnt;
  bad.dof_mask = 8;  // a mask on a ROV mode
  l.topside.onModeRequest(bad);
  l.runTo(12.0);
  const auto after = all<ModeConfirmationData>(l.from_topside);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[1].request_id, 43u);
  EXPECT_FALSE(after[1].accepted);
  EXPECT_NE(after[1].reason.find("not sent over the acoustic link"), std::string::npos);
  EXPECT_EQ(all<ModeRequestData>(l.from_vehicle).size(), 1u);
}

// The frame schedule: one frame per period at the phase, the first strictly after the start.
TEST(GatewaySchedule, OneFramePerPeriodAtThePhase) {
  FrameSchedule s(ScheduleOptions{3.0, 1.5, 1000});
  std::vector<double> due;
  for (int i = 1; i <= 200; ++i)
    if (s.due(i * 0.05)) due.push_back(i * 0.05);
  ASSERT_EQ(due.size(), 3u);
  EXPECT_NEAR(due[0], 1.5, 1e-9);
  EXPECT_NEAR(due[1], 4.5, 1e-9);
  EXPECT_NEAR(due[2], 7.5, 1e-9);
  FrameSchedule v(ScheduleOptions{3.0, 0.0, 1800});
  EXPECT_FALSE(v.due(3.0)) << "the first frame time is after the first call";
  EXPECT_FALSE(v.due(5.99));
  EXPECT_TRUE(v.due(6.0));
  EXPECT_FALSE(v.due(6.05));
}

// The frame-budget probe: what the image may take is the budget minus the frame without it and
// the image group's overhead; every vehicle frame stays within its budget with the image.
TEST(GatewayBudget, ProbeAndFramesWithinBudget) {
  auto sh = makeShared();
  const DirectionSchema& ds = sh->schema->direction(Direction::kVehicleToOperator);
  Message m(ds);
  m.set("vehicle_mode", "mode", 2)
      .set("vehicle_mode", "stopped", 0)
      .set("vehicle_mode", "dof_mask", 0);
  FrameEncoder enc(*sh->schema, Direction::kVehicleToOperator, sh->key, sh->frame);
  const size_t bare = enc.encode(m).bytes.size();
  EXPECT_EQ(imageRoom(m, *sh->schema, Direction::kVehicleToOperator, sh->key, sh->frame, 1800),
            1800 - bare - 11);
  EXPECT_EQ(imageRoom(m, *sh->schema, Direction::kVehicleToOperator, sh->key, sh->frame, bare + 11),
            0u);
  EXPECT_EQ(VehicleOptions{}.schedule.budget_bytes, 1800u)
      << "the one default (see VehicleOptions)";
  // A speckled sonar fan: the image fills the frame up to the budget, never beyond.
  for (const size_t budget : {size_t{600}, size_t{1800}}) {
    VehicleOptions vo;
    vo.schedule.budget_bytes = budget;
    Link l(vo);
    l.vehicle.onMode(modeOf(mode::kAuvUnt));
    l.vehicle.onNav(someNav());
    auto keep = std::make_shared<cv::Mat>(speckledFan());
    ImageData im;
    im.width = 600;
    im.height = 504;
    im.step = 1800;
    im.encoding = "bgr8";
    im.data = keep->data;
    im.size = keep->total() * keep->elemSize();
    im.owner = keep;
    l.vehicle.onSonarImage(im);
    ImageRequestData rq;
    rq.source = image_source::kSonar;
    l.vehicle.onWiredImageRequest(rq);
    l.runTo(7.0);
    int sent = 0;
    for (const LinkStatsData& s : all<LinkStatsData>(l.from_vehicle))
      if (s.event == link_event::kSent && !s.instant) {
        ++sent;
        EXPECT_LE(s.frame_bytes, budget);
        EXPECT_NE(std::find(s.groups.begin(), s.groups.end(), "image"), s.groups.end()) << budget;
      }
    EXPECT_EQ(sent, 2);
    EXPECT_FALSE(all<LinkImageData>(l.from_topside).empty());
  }
}

// The image fitting loop: a fan that fits goes whole; one that does not is sent with its dim
// tiles blacked out at the first black level that fits; none fits a tiny room.
TEST(GatewayImageFit, SonarBlackLevelsAndCameraBudget) {
  auto sh = makeShared();
  vq::VqCodec codec(*sh->codebook, *sh->mask);
  const cv::Mat fan = speckledFan();
  std::vector<size_t> sizes;  // the stream at each black level
  for (int level : sonarBlackLevels()) {
    cv::Mat src = fan.clone();
    if (level > 0) {
      std::vector<cv::Mat> ch;
      cv::split(fan, ch);
      src.setTo(cv::Scalar::all(0), cv::max(cv::max(ch[0], ch[1]), ch[2]) < level);
    }
    sizes.push_back(codec.encode(src).bytes.size());
  }
  const size_t whole = sizes[0];
  FittedImage f;
  ASSERT_TRUE(fitSonar(codec, fan, whole, f));
  EXPECT_EQ(f.black_level, 0);
  EXPECT_EQ(f.bytes.size(), whole);
  // a room the whole fan does not fit: the first level whose stream fits is taken
  const size_t room = whole / 2;
  size_t expect = 0;
  while (expect < sizes.size() && sizes[expect] > room) ++expect;
  ASSERT_LT(expect, sizes.size()) << "the speckle is below the last black level";
  ASSERT_GT(expect, 0u);
  ASSERT_TRUE(fitSonar(codec, fan, room, f));
  EXPECT_EQ(f.black_level, sonarBlackLevels()[expect]);
  EXPECT_EQ(f.bytes.size(), sizes[expect]);
  EXPECT_LE(f.bytes.size(), room);
  EXPECT_FALSE(fitSonar(codec, fan, 4, f));
  // camera: within the room and the ratio; no room for a header: nothing
  cv::Mat gray(492, 768, CV_8UC1);
  cv::randu(gray, 0, 255);
  CameraRequest rq;
  rq.ratio = 100;
  ASSERT_TRUE(fitCamera(gray, rq, 1000, f));
  EXPECT_LE(f.bytes.size(), 1000u);
  EXPECT_LE(f.bytes.size(), static_cast<size_t>(768 * 492 / 100) + 1);
  rq.roi_on = true;
  rq.roi[0] = 100;
  rq.roi[1] = 100;
  rq.roi[2] = 300;
  rq.roi[3] = 200;
  rq.roi_shift = 4;
  ASSERT_TRUE(fitCamera(gray, rq, 800, f));
  EXPECT_LE(f.bytes.size(), 800u);
  EXPECT_FALSE(fitCamera(gray, rq, 5, f));
  rq.ratio = 0;
  EXPECT_FALSE(fitCamera(gray, rq, 1000, f));
}

TEST(GatewayImageFit, ImageDataChecks) {
  std::vector<uint8_t> px(10 * 4 * 3, 7);
  ImageData im;
  im.width = 10;
  im.height = 4;
  im.step = 30;
  im.encoding = "rgb8";
  im.data = px.data();
  im.size = px.size();
  EXPECT_EQ(imageToMat(im, true).channels(), 3);
  EXPECT_EQ(imageToMat(im, false).channels(), 1);
  im.encoding = "yuv422";
  EXPECT_THROW(imageToMat(im, true), std::invalid_argument);
  im.encoding = "bgr8";
  im.size = 100;
  EXPECT_THROW(imageToMat(im, true), std::invalid_argument);
}

}  // namespace
}  // namespace hrov_comms
