// hrov_sim::TickProfile: the per-participant latencies of the lockstep ticks and who was last.
#include <gtest/gtest.h>

#include "hrov_sim/tick_profile.h"

namespace {

const hrov_sim::TickProfile::Row& row(const std::vector<hrov_sim::TickProfile::Row>& rows,
                                      const std::string& name) {
  for (const auto& r : rows)
    if (r.name == name) return r;
  throw std::runtime_error("no row " + name);
}

TEST(TickProfile, LatencyFromTickStartAndTheLastArrival) {
  hrov_sim::TickProfile p;
  // Tick 1 at 10 s: command after 1 ms, tether after 3 ms (last), woken at 3.5 ms.
  p.beginTick(10.0);
  p.arrived("cmd", 10.001);
  p.arrived("tether", 10.003);
  p.arrived("tether", 10.004);  // a second report of the same tick does not count
  p.endWait(10.0035);
  // Tick 2 at 20 s: tether after 1 ms, command after 2 ms (last), woken at 2 ms.
  p.beginTick(20.0);
  p.arrived("tether", 20.001);
  p.arrived("cmd", 20.002);
  p.endWait(20.002);
  // Tick 3: command after 5 ms (last), tether after 4 ms.
  p.beginTick(30.0);
  p.arrived("tether", 30.004);
  p.arrived("cmd", 30.005);
  p.endWait(30.006);
  p.phase("step", 0.0005);
  EXPECT_EQ(p.ticks(), 3u);
  const auto rows = p.rows();
  ASSERT_EQ(rows.size(), 5u);  // cmd, tether, wait, wake, step
  EXPECT_EQ(rows[0].name, "cmd");
  EXPECT_EQ(row(rows, "cmd").count, 3u);
  EXPECT_NEAR(row(rows, "cmd").median_s, 0.002, 1e-6);
  EXPECT_NEAR(row(rows, "cmd").mean_s, (0.001 + 0.002 + 0.005) / 3, 1e-6);
  EXPECT_EQ(row(rows, "cmd").last, 2u);
  EXPECT_EQ(row(rows, "tether").last, 1u);
  EXPECT_NEAR(row(rows, "tether").last_total_s, 0.0035, 1e-6);
  EXPECT_NEAR(row(rows, "cmd").last_total_s, 0.002 + 0.006, 1e-6);
  EXPECT_NEAR(row(rows, "tether").median_s, 0.003, 1e-6);
  EXPECT_NEAR(row(rows, "tether").p99_s, 0.004, 1e-6);
  EXPECT_NEAR(row(rows, "wait").median_s, 0.0035, 1e-6);
  EXPECT_NEAR(row(rows, "wake").p99_s, 0.001, 1e-6);
  EXPECT_EQ(row(rows, "step").count, 1u);
  EXPECT_NE(p.table().find("tether"), std::string::npos);
}

TEST(TickProfile, NothingCountsOutsideATick) {
  hrov_sim::TickProfile p;
  p.arrived("cmd", 1.0);
  p.endWait(2.0);
  EXPECT_EQ(p.ticks(), 0u);
  EXPECT_EQ(p.rows().size(), 2u);  // wait and wake, empty
  EXPECT_EQ(p.rows()[0].count, 0u);
}

TEST(TickProfile, JsonHasEveryRowAndEscapesNames) {
  hrov_sim::TickProfile p;
  p.beginTick(1.0);
  p.arrived("cmd", 1.002);
  p.arrived("odd \"name\\", 1.003);
  p.endWait(1.004);
  p.phase("sim step", 0.0005);
  const std::string j = p.json();
  EXPECT_EQ(j.rfind("{\"ticks\": 1, \"rows\": [{\"name\": \"cmd\", \"count\": 1, ", 0), 0u) << j;
  EXPECT_NE(j.find("\"median_ms\": 2.0000"), std::string::npos) << j;
  EXPECT_NE(j.find("{\"name\": \"odd \\\"name\\\\\", \"count\": 1"), std::string::npos) << j;
  EXPECT_NE(j.find("\"name\": \"wait\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"name\": \"sim step\""), std::string::npos) << j;
  EXPECT_EQ(j.substr(j.size() - 3), "]}\n");
}

}  // namespace
