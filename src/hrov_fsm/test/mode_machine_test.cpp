#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "hrov_fsm/mode_machine.h"

using namespace hrov_fsm;

namespace {
const Mode kModes[] = {Mode::kAuvUnt, Mode::kRovUnt, Mode::kAuvT, Mode::kRovT};
}

// Every (mode, operator request) pair: accepted iff exactly one of autonomy / tether changes,
// and a tether change to T only while the cable has not been released.
TEST(ModeMachine, EveryModeRequestPair) {
  for (Mode from : kModes)
    for (Mode to : kModes) {
      ModeMachine m(from);
      const Outcome o = m.request(to, 1.0);
      const bool aut = isAutonomous(from) != isAutonomous(to);
      const bool teth = isTethered(from) != isTethered(to);
      const bool expect = (aut != teth);  // exactly one changes
      EXPECT_EQ(o.accepted, expect) << modeName(from) << " -> " << modeName(to) << ": " << o.reason;
      EXPECT_EQ(m.mode(), expect ? to : from);
      if (!expect) {
        EXPECT_FALSE(o.reason.empty());
      }
    }
}

TEST(ModeMachine, ReleasedCableCannotReconnect) {
  ModeMachine m(Mode::kAuvT);
  EXPECT_TRUE(m.request(Mode::kAuvUnt, 1).accepted);
  const Outcome o = m.request(Mode::kAuvT, 2);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("released"), std::string::npos);
  ModeMachineConfig c;
  c.allow_reconnect = true;
  ModeMachine m2(Mode::kAuvT, c);
  m2.request(Mode::kAuvUnt, 1);
  EXPECT_TRUE(m2.request(Mode::kAuvT, 2).accepted);
}

TEST(ModeMachine, CableStaysAcrossAutonomySwitches) {
  ModeMachine m(Mode::kAuvT);
  EXPECT_TRUE(m.request(Mode::kRovT, 1).accepted);
  EXPECT_TRUE(m.request(Mode::kAuvT, 2).accepted);
  EXPECT_TRUE(isTethered(m.mode()));
}

// Every (mode, alert type, option) triple of the stop-and-ask mechanism.
TEST(ModeMachine, EveryAlertOptionInEveryMode) {
  const AlertType types[] = {AlertType::kTetherForce, AlertType::kObstacleEmergency, AlertType::kProximity};
  for (Mode from : kModes)
    for (AlertType type : types) {
      ModeMachine probe(from);
      Alert a;
      a.type = type;
      a.stops_vehicle = type != AlertType::kProximity;
      std::string why;
      const uint32_t id = probe.raise(a, 0.0, &why);
      const bool applicable = !(type == AlertType::kTetherForce && !isTethered(from)) &&
                              !(type == AlertType::kObstacleEmergency && !isAutonomous(from));
      EXPECT_EQ(id != 0, applicable) << modeName(from) << " type " << int(type) << ": " << why;
      if (!id) continue;
      EXPECT_EQ(probe.stopped(), a.stops_vehicle);
      for (const std::string& opt : ModeMachine::defaultOptions(type, from)) {
        ModeMachine m(from);
        const uint32_t i = m.raise(a, 0.0);
        ASSERT_NE(i, 0u);
        const Outcome o = m.answer(i, opt, 1.0);
        EXPECT_TRUE(o.accepted) << opt << ": " << o.reason;
        EXPECT_FALSE(m.stopped());
        EXPECT_TRUE(m.pending().empty());
        Mode expect = from;
        if (opt == "disconnect") expect = makeMode(isAutonomous(from), false);
        if (opt == "switch_to_rov") expect = makeMode(false, isTethered(from));
        EXPECT_EQ(m.mode(), expect) << modeName(from) << " " << opt;
      }
    }
}

TEST(ModeMachine, PendingAlertRules) {
  std::vector<std::string> log;
  ModeMachine m(Mode::kAuvT, {}, [&](double, const std::string& c, const std::string& t) { log.push_back(c + ": " + t); });
  Alert a;
  a.type = AlertType::kTetherForce;
  a.stops_vehicle = true;
  a.text = "tether force 52 N";
  const uint32_t id = m.raise(a, 5.0);
  ASSERT_NE(id, 0u);
  EXPECT_TRUE(m.stopped());
  // A second alert of the same type is not stacked.
  EXPECT_EQ(m.raise(a, 5.1), 0u);
  // A wrong option or a wrong id changes nothing.
  EXPECT_FALSE(m.answer(id, "fly", 6).accepted);
  EXPECT_FALSE(m.answer(id + 7, "dismiss", 6).accepted);
  EXPECT_TRUE(m.stopped());
  // A mode request unrelated to the options is refused while stopped...
  EXPECT_FALSE(m.request(Mode::kRovUnt, 6).accepted);
  // ...but one equal to an option's effect answers the alert.
  const Outcome o = m.request(Mode::kAuvUnt, 7);
  EXPECT_TRUE(o.accepted);
  EXPECT_EQ(m.mode(), Mode::kAuvUnt);
  EXPECT_FALSE(m.stopped());
  bool logged_alarm = false, logged_mode = false;
  for (const auto& l : log) {
    logged_alarm |= l.rfind("ALARM: alert 1", 0) == 0;
    logged_mode |= l.find("MODE: AUV-T -> AUV-UNT (alert 1: disconnect)") == 0;
  }
  EXPECT_TRUE(logged_alarm);
  EXPECT_TRUE(logged_mode);
}

TEST(ModeMachine, NamesRoundTrip) {
  for (Mode m : kModes) {
    EXPECT_EQ(modeFromName(modeName(m)), m);
    EXPECT_EQ(modeFromValue(static_cast<int>(m)), m);
  }
  EXPECT_EQ(modeFromName("auv_t"), Mode::kAuvT);
  EXPECT_FALSE(modeFromName("AUV").has_value());
  EXPECT_FALSE(modeFromValue(0).has_value());
  EXPECT_FALSE(modeFromValue(5).has_value());
}
