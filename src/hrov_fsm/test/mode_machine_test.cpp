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
  const AlertType types[] = {AlertType::kTetherForce, AlertType::kObstacleEmergency,
                             AlertType::kProximity};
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
  ModeMachine m(Mode::kAuvT, {}, [&](double, const std::string& c, const std::string& t) {
    log.push_back(c + ": " + t);
  });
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

// ---- Co-control (issue 21): a DOF mask on the AUV modes (CO-T / CO-UNT) -------------------
namespace {
struct St {
  Mode mode;
  uint8_t mask;
};
int levelOf(const St& s) { return isAutonomous(s.mode) ? (s.mask ? 1 : 2) : 0; }
// The states reachable with the masks of the tests: the four plain modes and CO-T/CO-UNT with
// one, two and every DOF.
std::vector<St> coStates() {
  std::vector<St> v;
  for (Mode m : kModes) {
    v.push_back({m, 0});
    if (isAutonomous(m))
      for (uint8_t k : {uint8_t(kDofYaw), uint8_t(kDofSurge | kDofYaw), kDofAll})
        v.push_back({m, k});
  }
  return v;
}
}  // namespace

// Every (state, requested state) pair: accepted iff it changes something and not the tether
// together with the autonomy level (ROV < CO < AUV) or the mask, as for the four modes.
TEST(ModeMachine, EveryCoControlRequestPair) {
  for (const St& from : coStates())
    for (const St& to : coStates()) {
      ModeMachine m(from.mode);
      if (from.mask) {
        ASSERT_TRUE(m.request(from.mode, 0.5, "setup", from.mask).accepted);
      }
      const Outcome o = m.request(to.mode, 1.0, "operator", to.mask);
      const bool same = from.mode == to.mode && from.mask == to.mask;
      const bool teth = isTethered(from.mode) != isTethered(to.mode);
      const bool other = levelOf(from) != levelOf(to) || from.mask != to.mask;
      const bool expect = !same && !(teth && other);
      const std::string what = modeLabel(from.mode, from.mask) + "/" + maskName(from.mask) +
                               " -> " + modeLabel(to.mode, to.mask) + "/" + maskName(to.mask);
      EXPECT_EQ(o.accepted, expect) << what << ": " << o.reason;
      EXPECT_EQ(m.mode(), expect ? to.mode : from.mode) << what;
      EXPECT_EQ(m.dofMask(), expect ? to.mask : from.mask) << what;
      EXPECT_EQ(o.dof_mask, m.dofMask()) << what;
      EXPECT_EQ(isTethered(m.mode()), expect ? isTethered(to.mode) : isTethered(from.mode)) << what;
      if (!expect) {
        EXPECT_FALSE(o.reason.empty()) << what;
      }
    }
}

TEST(ModeMachine, BadMasksRefusedWithReason) {
  std::vector<std::string> log;
  ModeMachine m(Mode::kRovT, {}, [&](double, const std::string& c, const std::string& t) {
    log.push_back(c + ": " + t);
  });
  Outcome o = m.request(Mode::kRovT, 1, "operator", kDofYaw);  // a mask on a ROV mode
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("only to the AUV modes"), std::string::npos) << o.reason;
  for (int bad : {16, 255, -1}) {
    o = m.request(Mode::kAuvT, 1, "operator", bad);
    EXPECT_FALSE(o.accepted) << bad;
    EXPECT_NE(o.reason.find(std::to_string(bad) + " outside [0, 15]"), std::string::npos)
        << o.reason;
  }
  EXPECT_EQ(m.mode(), Mode::kRovT);
  EXPECT_EQ(m.dofMask(), 0);
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.back().find("refused"), std::string::npos) << log.back();
  for (int k = 1; k <= kDofAll; ++k) EXPECT_EQ(checkMask(Mode::kAuvUnt, k), "") << k;
}

TEST(ModeMachine, CoControlLogbookAndNames) {
  std::vector<std::string> log;
  ModeMachine m(Mode::kAuvT, {}, [&](double, const std::string& c, const std::string& t) {
    log.push_back(c + ": " + t);
  });
  ASSERT_TRUE(m.request(Mode::kAuvT, 1, "operator", kDofYaw).accepted);
  EXPECT_TRUE(m.coControl());
  ASSERT_TRUE(m.request(Mode::kAuvT, 2, "operator", kDofYaw | kDofSurge).accepted);
  ASSERT_TRUE(m.request(Mode::kAuvUnt, 3, "operator", kDofYaw | kDofSurge)
                  .accepted);  // cable off, mask kept
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log[0], "MODE: AUV-T -> CO-T [yaw] (operator)");
  EXPECT_EQ(log[1], "MODE: CO-T [yaw] -> CO-T [surge+yaw] (operator)");
  EXPECT_EQ(log[2], "MODE: CO-T [surge+yaw] -> CO-UNT [surge+yaw] (operator)");
  // Released: no reconnection in co-control either.
  const Outcome o = m.request(Mode::kAuvT, 4, "operator", kDofYaw | kDofSurge);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.reason.find("released"), std::string::npos);
  EXPECT_EQ(modeLabel(Mode::kAuvUnt, 0), "AUV-UNT");
  EXPECT_EQ(modeLabel(Mode::kRovT, 0), "ROV-T");
  EXPECT_EQ(maskFromName("surge+yaw"), uint8_t(kDofSurge | kDofYaw));
  EXPECT_EQ(maskFromName("Heave,sway"), uint8_t(kDofVertical | kDofSway));
  EXPECT_EQ(maskFromName("depth"), uint8_t(kDofVertical));
  EXPECT_EQ(maskFromName("all"), kDofAll);
  EXPECT_EQ(maskFromName("none"), uint8_t(0));
  std::string why;
  EXPECT_FALSE(maskFromName("yaw+roll", &why).has_value());
  EXPECT_NE(why.find("'roll'"), std::string::npos) << why;
  for (int k = 0; k <= kDofAll; ++k)
    EXPECT_EQ(maskFromName(maskName(static_cast<uint8_t>(k))), uint8_t(k)) << k;
}

// The emergencies of the four modes apply in co-control with the same options; their effects:
// switch_to_rov gives every DOF to the operator, disconnect keeps the mask (the cable is the
// only change). A mode request equal to an option's effect answers the alert.
TEST(ModeMachine, CoControlAlertsEveryOption) {
  const AlertType types[] = {AlertType::kTetherForce, AlertType::kObstacleEmergency,
                             AlertType::kProximity};
  for (Mode from : {Mode::kAuvT, Mode::kAuvUnt})
    for (AlertType type : types) {
      const uint8_t mask = kDofYaw;
      Alert a;
      a.type = type;
      a.stops_vehicle = type != AlertType::kProximity;
      {
        ModeMachine probe(from);
        ASSERT_TRUE(probe.request(from, 0.1, "setup", mask).accepted);
        const uint32_t id = probe.raise(a, 0.2);
        EXPECT_EQ(id != 0, !(type == AlertType::kTetherForce && !isTethered(from)))
            << modeName(from);
        if (!id) continue;
        EXPECT_EQ(probe.pending().front().options, ModeMachine::defaultOptions(type, from));
      }
      for (const std::string& opt : ModeMachine::defaultOptions(type, from)) {
        for (bool by_request : {false, true}) {
          ModeMachine m(from);
          ASSERT_TRUE(m.request(from, 0.1, "setup", mask).accepted);
          const uint32_t id = m.raise(a, 0.2);
          ASSERT_NE(id, 0u);
          Mode em = from;
          uint8_t ek = mask;
          if (opt == "disconnect") em = makeMode(true, false);
          if (opt == "switch_to_rov") {
            em = makeMode(false, isTethered(from));
            ek = 0;
          }
          if (by_request && em == from && ek == mask) continue;  // no mode change to request
          const Outcome o =
              by_request ? m.request(em, 1.0, "operator", ek) : m.answer(id, opt, 1.0);
          EXPECT_TRUE(o.accepted) << modeName(from) << " " << opt << ": " << o.reason;
          EXPECT_TRUE(m.pending().empty()) << opt;
          EXPECT_EQ(m.mode(), em) << opt;
          EXPECT_EQ(m.dofMask(), ek) << opt;
        }
      }
      if (a.stops_vehicle) {  // while stopped, an unrelated request (a mask change) is refused
        ModeMachine m(from);
        ASSERT_TRUE(m.request(from, 0.1, "setup", mask).accepted);
        if (m.raise(a, 0.2) == 0) continue;
        EXPECT_FALSE(m.request(from, 1.0, "operator", kDofAll).accepted);
        EXPECT_EQ(m.dofMask(), mask);
      }
    }
}

// Issue 19: "surface" as an answer of a fault alert. The mode is kept, the machine is stopped
// and surfacing until the operator's next accepted mode request (the current mode resumes it).
TEST(ModeMachine, SurfaceAnswerSurfacesUntilTheNextModeRequest) {
  std::vector<std::string> log;
  ModeMachine m(Mode::kAuvUnt, {}, [&](double, const std::string& c, const std::string& t) {
    log.push_back(c + ": " + t);
  });
  Alert a;
  a.type = AlertType::kOther;
  a.stops_vehicle = true;
  a.text = "fault: depth_stuck depth";
  a.options = {"switch_to_rov", "continue", "surface"};
  const uint32_t id = m.raise(a, 5.0);
  ASSERT_NE(id, 0u);
  EXPECT_FALSE(m.surfacing());
  const Outcome o = m.answer(id, "surface", 6.0);
  EXPECT_TRUE(o.accepted);
  EXPECT_EQ(o.mode, Mode::kAuvUnt);
  EXPECT_TRUE(m.surfacing());
  EXPECT_TRUE(m.stopped());  // every source overridden while surfacing
  EXPECT_TRUE(m.pending().empty());
  bool logged = false;
  for (const auto& l : log) logged |= l.rfind("MODE: surfacing in AUV-UNT (alert 1)", 0) == 0;
  EXPECT_TRUE(logged);
  // The current mode again resumes it; a new alert is not blocked by the surfacing.
  EXPECT_TRUE(m.request(Mode::kAuvUnt, 7.0).accepted);
  EXPECT_FALSE(m.surfacing());
  EXPECT_FALSE(m.stopped());
  EXPECT_EQ(log.back(), "MODE: surfacing ended (operator: resume AUV-UNT)");
  // A hand-over ends it as well (a mode change, not refused while surfacing).
  const uint32_t id2 = m.raise(a, 8.0);
  ASSERT_NE(id2, 0u);
  EXPECT_TRUE(m.answer(id2, "surface", 9.0).accepted);
  EXPECT_TRUE(m.surfacing());
  const Outcome o2 = m.request(Mode::kRovUnt, 10.0);
  EXPECT_TRUE(o2.accepted);
  EXPECT_EQ(m.mode(), Mode::kRovUnt);
  EXPECT_FALSE(m.surfacing());
  // "surface" is only an answer where the alert offers it.
  Alert b = a;
  b.options = {"acknowledge"};
  const uint32_t id3 = m.raise(b, 11.0);
  ASSERT_NE(id3, 0u);
  EXPECT_FALSE(m.answer(id3, "surface", 12.0).accepted);
  EXPECT_FALSE(m.surfacing());
  // A refused mode request while surfacing leaves it surfacing (nothing half applied).
  ModeMachine m2(Mode::kAuvUnt);
  Alert c = a;
  const uint32_t id4 = m2.raise(c, 1.0);
  ASSERT_TRUE(m2.answer(id4, "surface", 2.0).accepted);
  EXPECT_FALSE(m2.request(Mode::kRovT, 3.0).accepted);  // autonomy and tether at once
  EXPECT_TRUE(m2.surfacing());
}
