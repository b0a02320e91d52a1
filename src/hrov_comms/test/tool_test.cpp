// End-to-end test of the hrov_codec executable.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct ToolRun {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

ToolRun run(const std::string& args, const std::string& dir) {
  const std::string o = dir + "/stdout", e = dir + "/stderr";
  const std::string cmd = std::string(HROV_CODEC_EXE) + " " + args + " >" + o + " 2>" + e;
  ToolRun r;
  const int st = std::system(cmd.c_str());
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

class ToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/hrov_codec_test_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }
  std::string dir_;
};

}  // namespace

TEST_F(ToolTest, ReportJson) {
  const ToolRun r = run("report --json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"operator_to_vehicle\""), std::string::npos);
  EXPECT_NE(r.out.find("\"hrov_state\": 174"), std::string::npos);
  EXPECT_NE(r.out.find("\"support_ship_position\": 51"), std::string::npos);
  const ToolRun t = run("report", dir_);
  ASSERT_EQ(t.status, 0);
  EXPECT_NE(t.out.find("hrov_state"), std::string::npos);
}

// Issue 21: the gateway schema's co-control fields and their bit counts in the report.
TEST_F(ToolTest, ReportJsonGatewaySchemaCoControlFields) {
  std::string gw = HROV_COMMS_SCHEMA_FILE;
  gw.replace(gw.rfind("schema.yaml"), std::string("schema.yaml").size(), "gateway_schema.yaml");
  const ToolRun r = run("report --json --schema " + gw, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"\"dof_mask\": 4", "\"joystick_commands\": 78", "\"joystick_valid\": 6",
                        "\"operational_mode_flag\": 2", "\"vehicle_mode\": 7"})
    EXPECT_NE(r.out.find(f), std::string::npos) << f << " in\n" << r.out;
}

TEST_F(ToolTest, KeygenEncodeDecodeAndRejections) {
  const std::string key = dir_ + "/link.key", frame = dir_ + "/f.bin";
  ASSERT_EQ(run("keygen " + key, dir_).status, 0);
  EXPECT_EQ(run("keygen " + key, dir_).status, 1);  // never overwrites silently
  const std::string values =
      "'{\"hrov_state\": {\"northing\": 4300000.1234, \"easting\": 492000.5, \"surge\": 0.2, "
      "\"sway\": 0, \"heave\": 0, \"yaw_rate\": 1, \"roll\": 0, \"pitch\": 0, \"yaw\": 200, "
      "\"depth\": 10, \"altitude\": 2}, \"obstacle_distance\": {\"value\": 80}}'";
  const ToolRun e = run("encode --key " + key + " --direction vehicle_to_operator --json " +
                            values + " --out " + frame + " --seq 7",
                        dir_);
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.err.find("1 field(s) clamped"), std::string::npos) << e.err;
  const ToolRun d = run("decode --key " + key + " " + frame, dir_);
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("\"northing\": 4300000.123"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("\"yaw\": -160.000"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("\"value\": 60.00"), std::string::npos) << d.out;
  EXPECT_NE(d.err.find("seq 7"), std::string::npos);

  // Values from a file, other direction.
  {
    std::ofstream v(dir_ + "/v.json");
    v << R"({"operational_mode_flag": {"value": 2}, "mission_file": {"text": "GO\n"}})";
  }
  ASSERT_EQ(run("encode --key " + key + " --direction operator_to_vehicle --json @" + dir_ +
                    "/v.json --out " + dir_ + "/g.bin",
                dir_)
                .status,
            0);
  const ToolRun g = run("decode --key " + key + " " + dir_ + "/g.bin", dir_);
  ASSERT_EQ(g.status, 0) << g.err;
  EXPECT_NE(g.out.find("\"text\": \"GO\\n\""), std::string::npos) << g.out;

  // A corrupted frame exits 1 with the reason on stderr.
  std::string bytes = slurp(frame);
  bytes[12] ^= 0x01;
  { std::ofstream(dir_ + "/bad.bin", std::ios::binary) << bytes; }
  const ToolRun b = run("decode --key " + key + " " + dir_ + "/bad.bin", dir_);
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.err.find("bad_crc"), std::string::npos) << b.err;
  EXPECT_TRUE(b.out.empty());
  // Another key: forged.
  ASSERT_EQ(run("keygen " + dir_ + "/other.key", dir_).status, 0);
  const ToolRun f = run("decode --key " + dir_ + "/other.key " + frame, dir_);
  EXPECT_EQ(f.status, 1);
  EXPECT_NE(f.err.find("bad_mac"), std::string::npos) << f.err;
  // Wrong direction requested.
  const ToolRun w = run("decode --key " + key + " --direction operator_to_vehicle " + frame, dir_);
  EXPECT_EQ(w.status, 1);
  EXPECT_NE(w.err.find("wrong_direction"), std::string::npos) << w.err;
  // Bad values: NaN-like string, unknown field.
  const ToolRun n = run("encode --key " + key +
                            " --direction vehicle_to_operator --json "
                            "'{\"task_flag\": {\"valu\": 1}}' --out " +
                            dir_ + "/x.bin",
                        dir_);
  EXPECT_EQ(n.status, 1);
  EXPECT_NE(n.err.find("task_flag.valu"), std::string::npos) << n.err;
  EXPECT_EQ(run("encode --bogus", dir_).status, 2);
}
