// The harness nodelets' parameters through the reading functions they run (issue 16):
// config/uplink_bundle.yaml loads; UplinkBundleNodelet's and RecorderNodelet's refusals
// (required lists, empty and repeated topics, bounds, choices, typo keys) name the field.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "harness_options.h"
#include "hrov_common/ros/param_loader.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kDir = HROV_BRINGUP_CONFIG_DIR;
const std::set<std::string> kUplinkFiles = {"uplink_bundle.yaml"};
// The other nodelets' files (nav, control, refsel, fsm, wired link, simulator): read and
// tested by their own packages.
const std::set<std::string> kOtherPackages = {"control.yaml", "fsm.yaml", "nav.yaml",
                                              "refsel.yaml",  "sim.yaml", "wired_link.yaml"};

std::vector<std::string> uplinkProblems(const XmlRpc::XmlRpcValue& v,
                                        hrov_bringup::UplinkBundleOptions* out = nullptr) {
  hrov::ParamLoader p(v, "hrov_bringup/UplinkBundleNodelet");
  const auto o = hrov_bringup::readUplinkBundleOptions(p);
  if (out) *out = o;
  return p.problems();
}

std::vector<std::string> recorderProblems(const XmlRpc::XmlRpcValue& v,
                                          hrov_bringup::RecorderOptions* out = nullptr) {
  hrov::ParamLoader p(v, "hrov_bringup/RecorderNodelet");
  const auto o = hrov_bringup::readRecorderOptions(p);
  if (out) *out = o;
  return p.problems();
}

XmlRpc::XmlRpcValue uplinkFile() {
  return hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/uplink_bundle.yaml");
}

XmlRpc::XmlRpcValue list(const std::vector<std::string>& items) {
  XmlRpc::XmlRpcValue v;
  v.setSize(static_cast<int>(items.size()));
  for (size_t i = 0; i < items.size(); ++i) v[static_cast<int>(i)] = items[i];
  return v;
}

}  // namespace

TEST(ConfigFiles, EveryFileOfConfigIsCovered) {
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(kUplinkFiles.count(n) || kOtherPackages.count(n))
        << n << " is not listed by this test";
  }
}

TEST(ConfigFiles, UplinkBundleFileLoads) {
  hrov_bringup::UplinkBundleOptions o;
  const auto probs = uplinkProblems(uplinkFile(), &o);
  EXPECT_TRUE(probs.empty()) << joined(probs);
  EXPECT_EQ(o.topics.size(), 6u);
  EXPECT_EQ(o.topics.front(), "/topside/nav/state");
  EXPECT_EQ(o.max_held, 10000);
}

TEST(UplinkBundleParams, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = uplinkFile();
  v["max_hold"] = 5;
  const auto probs = uplinkProblems(v);
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("unknown parameter ~max_hold"), std::string::npos) << probs[0];
}

TEST(UplinkBundleParams, TopicsAreRequiredNonEmptyAndDistinct) {
  XmlRpc::XmlRpcValue none;
  none["bundle_topic"] = std::string("sim/uplink_bundle");
  EXPECT_TRUE(
      anyContains(uplinkProblems(none), "~topics (the /topside topics to bundle) is required"));
  XmlRpc::XmlRpcValue empty = uplinkFile();
  empty["topics"] = list({});
  EXPECT_TRUE(anyContains(uplinkProblems(empty), "must not be empty"));
  XmlRpc::XmlRpcValue twice = uplinkFile();
  twice["topics"] = list({"/topside/mode", "/topside/alerts", "/topside/mode"});
  const auto p2 = uplinkProblems(twice);
  ASSERT_EQ(p2.size(), 1u) << joined(p2);
  EXPECT_NE(p2[0].find("'/topside/mode' is listed twice"), std::string::npos) << p2[0];
  XmlRpc::XmlRpcValue blank = uplinkFile();
  blank["topics"] = list({"/topside/mode", ""});
  EXPECT_TRUE(anyContains(uplinkProblems(blank), "~topics[1] is empty"));
  XmlRpc::XmlRpcValue typed = uplinkFile();
  typed["topics"] = 3;
  EXPECT_TRUE(anyContains(uplinkProblems(typed), "~topics: expected a list of strings"));
}

TEST(UplinkBundleParams, MaxHeldBounds) {
  for (int bad : {0, -1, 1000001}) {
    XmlRpc::XmlRpcValue v = uplinkFile();
    v["max_held"] = bad;
    const auto probs = uplinkProblems(v);
    ASSERT_EQ(probs.size(), 1u) << joined(probs);
    EXPECT_NE(probs[0].find("~max_held = " + std::to_string(bad) + " is outside [1, 1000000]"),
              std::string::npos)
        << probs[0];
  }
  for (int good : {1, 1000000}) {
    XmlRpc::XmlRpcValue v = uplinkFile();
    v["max_held"] = good;
    EXPECT_TRUE(uplinkProblems(v).empty());
  }
  XmlRpc::XmlRpcValue e = uplinkFile();
  e["bundle_topic"] = std::string("");
  EXPECT_TRUE(anyContains(uplinkProblems(e), "~bundle_topic is empty"));
}

TEST(RecorderParams, RequiredChoicesAndBounds) {
  XmlRpc::XmlRpcValue ok;
  ok["bag"] = std::string("/tmp/x.bag");
  ok["topics"] = list({"/a", "/topside/scenario"});
  ok["compression"] = std::string("lz4");
  hrov_bringup::RecorderOptions o;
  EXPECT_TRUE(recorderProblems(ok, &o).empty());
  EXPECT_EQ(o.stop_topic, "topside/scenario");
  EXPECT_EQ(o.queue_size, 100000);
  XmlRpc::XmlRpcValue none;
  const auto p0 = recorderProblems(none);
  EXPECT_TRUE(anyContains(p0, "~bag is required")) << joined(p0);
  EXPECT_TRUE(anyContains(p0, "~topics is required")) << joined(p0);
  XmlRpc::XmlRpcValue bad = ok;
  bad["compression"] = std::string("zstd");
  bad["queue_size"] = 0;
  bad["topcis"] = list({"/b"});
  const auto p1 = recorderProblems(bad);
  EXPECT_EQ(p1.size(), 3u) << joined(p1);
  EXPECT_TRUE(anyContains(p1, "~compression")) << joined(p1);
  EXPECT_TRUE(anyContains(p1, "~queue_size = 0 is outside [1, 10000000]")) << joined(p1);
  EXPECT_TRUE(anyContains(p1, "unknown parameter ~topcis")) << joined(p1);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
