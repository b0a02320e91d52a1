// The DVL-A50 driver core on JSON lines written in the protocol's format (test/data), and the TCP
// client against a loopback server that drops the connection in the middle of a line.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "hrov_ardusub/dvl_a50.h"

using namespace hrov_ardusub;

namespace {

std::string dataFile() { return std::string(HROV_ARDUSUB_TEST_DATA) + "/dvl_a50_lines.jsonl"; }

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

TEST(DvlParser, LinesInTheProtocolsFormat) {
  DvlParser p;
  std::vector<DvlVelocity> v;
  std::vector<DvlDeadReckoning> dr;
  std::vector<DvlResponse> resp;
  std::vector<std::string> why;
  p.on_velocity = [&](const DvlVelocity& x) { v.push_back(x); };
  p.on_dead_reckoning = [&](const DvlDeadReckoning& x) { dr.push_back(x); };
  p.on_response = [&](const DvlResponse& x) { resp.push_back(x); };
  p.on_malformed = [&](const std::string&, const std::string& w) { why.push_back(w); };
  const std::string all = readAll(dataFile());
  ASSERT_FALSE(all.empty());
  // The stream in irregular pieces, as TCP delivers it.
  for (size_t i = 0; i < all.size(); i += 37)
    p.feed(all.data() + i, std::min<size_t>(37, all.size() - i));
  // Valid, invalid (no bottom lock), status 1, and the last valid one; the one cut short and
  // the one missing vx are malformed; the old text line is not JSON.
  ASSERT_EQ(v.size(), 4u);
  EXPECT_TRUE(v[0].valid);
  EXPECT_DOUBLE_EQ(v[0].vx, 0.2512);
  EXPECT_DOUBLE_EQ(v[0].vy, -0.0313);
  EXPECT_DOUBLE_EQ(v[0].vz, 0.0051);
  EXPECT_DOUBLE_EQ(v[0].fom, 0.0023);
  EXPECT_DOUBLE_EQ(v[0].altitude, 2.41);
  EXPECT_DOUBLE_EQ(v[0].covariance[1], -1.2e-07);
  EXPECT_EQ(v[0].time_of_validity_us, 1638191471563017LL);
  EXPECT_EQ(v[0].time_of_transmission_us, 1638191471752336LL);
  EXPECT_FALSE(v[1].valid);  // out of the water / no lock: not a zero velocity
  EXPECT_TRUE(std::isnan(v[1].vx) && std::isnan(v[1].vy) && std::isnan(v[1].vz));
  EXPECT_TRUE(std::isnan(v[1].altitude));
  EXPECT_FALSE(v[2].valid);  // status 1: an operational issue
  EXPECT_TRUE(std::isnan(v[2].vx));
  EXPECT_DOUBLE_EQ(v[2].altitude, 3.2);
  EXPECT_TRUE(v[3].valid);
  EXPECT_DOUBLE_EQ(v[3].vx, 0.31);
  ASSERT_EQ(dr.size(), 1u);
  EXPECT_DOUBLE_EQ(dr[0].x, 12.43);
  EXPECT_DOUBLE_EQ(dr[0].yaw, 13.2);
  ASSERT_EQ(resp.size(), 2u);
  EXPECT_EQ(resp[0].response_to, "calibrate_gyro");
  EXPECT_TRUE(resp[0].success);
  EXPECT_FALSE(resp[1].success);
  EXPECT_EQ(resp[1].error_message, "speed_of_sound out of range");
  EXPECT_EQ(p.stats().malformed, 3u);
  ASSERT_EQ(why.size(), 3u);
  EXPECT_NE(why[0].find("not JSON"), std::string::npos);
  EXPECT_NE(why[1].find("'vx' is missing"), std::string::npos) << why[1];
  EXPECT_NE(why[2].find("not JSON"), std::string::npos);  // cut short
  EXPECT_EQ(p.stats().velocity_invalid, 2u);
}

TEST(DvlParser, MountingYawRotatesIntoTheBodyFrame) {
  DvlConfig c;
  c.mounting_yaw_deg = 90.0;  // DVL x points to starboard
  DvlParser p(c);
  DvlVelocity got;
  p.on_velocity = [&](const DvlVelocity& x) { got = x; };
  ASSERT_TRUE(p.parseLine(
      R"({"type":"velocity","vx":0.5,"vy":0.0,"vz":0.1,"fom":0.01,"altitude":1.0,)"
      R"("covariance":[[4e-6,0,0],[0,1e-6,0],[0,0,1e-6]],"velocity_valid":true,"status":0})"));
  EXPECT_NEAR(got.vx, 0.0, 1e-12);
  EXPECT_NEAR(got.vy, 0.5, 1e-12);
  EXPECT_NEAR(got.vz, 0.1, 1e-12);
  EXPECT_NEAR(got.covariance[0], 1e-6, 1e-15);  // the variances swap
  EXPECT_NEAR(got.covariance[4], 4e-6, 1e-15);
  c.mounting_yaw_deg = 200;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(DvlParser, OverlongLineIsDroppedAndTheNextOneParsed) {
  DvlParser p;
  int n = 0;
  p.on_response = [&](const DvlResponse&) { ++n; };
  std::string junk(DvlParser::kMaxLine + 10, 'x');
  junk += "\n{\"type\":\"response\",\"response_to\":\"get_config\",\"success\":true}\n";
  p.feed(junk.data(), junk.size());
  EXPECT_EQ(p.stats().truncated, 1u);
  EXPECT_EQ(n, 1);
}

TEST(DvlCommands, LinesAndBounds) {
  EXPECT_EQ(dvlResetDeadReckoning(), "{\"command\":\"reset_dead_reckoning\"}\n");
  EXPECT_EQ(dvlCalibrateGyro(), "{\"command\":\"calibrate_gyro\"}\n");
  DvlSetConfig c;
  c.speed_of_sound = 1500;
  const std::string line = dvlSetConfig(c);
  EXPECT_NE(line.find("\"command\":\"set_config\""), std::string::npos);
  EXPECT_NE(line.find("\"speed_of_sound\":1500"), std::string::npos);
  EXPECT_EQ(line.back(), '\n');
  c.speed_of_sound = 340;
  try {
    dvlSetConfig(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_of_sound = 340 is outside [1400, 1600]"),
              std::string::npos);
  }
  c.speed_of_sound = 1500;
  c.range_mode = "far; rm -rf";
  EXPECT_THROW(dvlSetConfig(c), std::invalid_argument);
}

// A DVL on loopback: sends one report, half of the next, drops the connection; the client
// drops the half line (truncated, never parsed), reconnects after its backoff and reads on.
TEST(DvlClient, DisconnectInTheMiddleOfALineThenReconnect) {
  const int srv = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(srv, 0);
  const int one = 1;
  setsockopt(srv, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(bind(srv, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  ASSERT_EQ(listen(srv, 2), 0);
  socklen_t len = sizeof(a);
  getsockname(srv, reinterpret_cast<sockaddr*>(&a), &len);
  DvlClient client("127.0.0.1", ntohs(a.sin_port));
  std::vector<DvlVelocity> v;
  client.parser().on_velocity = [&](const DvlVelocity& x) { v.push_back(x); };
  const std::string full =
      R"({"type":"velocity","vx":0.2,"vy":0.0,"vz":0.0,"fom":0.01,"altitude":2.0,"covariance":[[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]],"velocity_valid":true,"status":0})"
      "\n";
  auto serveOnce = [&](const std::string& bytes) {
    int c = -1;
    const double until = now() + 5.0;
    while (c < 0 && now() < until) {
      client.poll(10);
      pollfd pf{srv, POLLIN, 0};
      if (poll(&pf, 1, 10) > 0) c = accept(srv, nullptr, nullptr);
    }
    if (c < 0) return false;
    const ssize_t w = write(c, bytes.data(), bytes.size());
    const double drain = now() + 5.0;
    const size_t before = client.parser().stats().velocity + client.parser().stats().truncated;
    close(c);
    // Until the client has seen what was sent and the close.
    while (now() < drain &&
           (client.connected() ||
            client.parser().stats().velocity + client.parser().stats().truncated == before))
      client.poll(10);
    return w == static_cast<ssize_t>(bytes.size());
  };
  ASSERT_TRUE(serveOnce(full + full.substr(0, 60)));
  EXPECT_EQ(v.size(), 1u);
  EXPECT_EQ(client.parser().stats().truncated, 1u);
  EXPECT_EQ(client.parser().stats().malformed, 0u);  // the half line was never parsed
  ASSERT_TRUE(serveOnce(full));                      // after the backoff
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(client.parser().stats().connections, 2u);
  close(srv);
}
