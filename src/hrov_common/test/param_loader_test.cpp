// hrov::ParamLoader: types, bounds, unknown keys, nested groups, YAML files (issue 16).
#include "hrov_common/ros/param_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace {

XmlRpc::XmlRpcValue sample() {
  XmlRpc::XmlRpcValue v;
  v["rate_hz"] = 20.0;
  v["count"] = 3;
  v["enabled"] = true;
  v["name"] = std::string("hrov");
  v["gains"].setSize(2);
  v["gains"][0] = 1.5;
  v["gains"][1] = 2;
  v["group"]["a"] = 1.0;
  v["group"]["b"] = std::string("x");
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/param_loader_testXXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  std::FILE* f = fdopen(fd, "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return name;
}

TEST(ParamLoader, ReadsEveryTypeAndAcceptsKnownKeys) {
  hrov::ParamLoader p(sample(), "test");
  EXPECT_DOUBLE_EQ(p.number("rate_hz", 1.0, 0.1, 100.0, "Hz"), 20.0);
  EXPECT_EQ(p.integer("count", 0, 0, 10), 3);
  EXPECT_TRUE(p.flag("enabled", false));
  EXPECT_EQ(p.text("name", ""), "hrov");
  EXPECT_EQ(p.numbers("gains", {}, 0.0, 10.0, 2, 2), (std::vector<double>{1.5, 2.0}));
  EXPECT_DOUBLE_EQ(p.number("group/a", 0.0, 0.0, 2.0), 1.0);
  EXPECT_EQ(p.choice("group/b", "y", {"x", "y"}), "x");
  EXPECT_DOUBLE_EQ(p.number("absent", 7.0, 0.0, 10.0), 7.0);  // default
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_NO_THROW(p.finish());
}

TEST(ParamLoader, UnknownKeyIsRefusedByName) {
  hrov::ParamLoader p(sample(), "test");
  p.number("rate_hz", 1.0, 0.1, 100.0);
  p.integer("count", 0, 0, 10);
  p.flag("enabled", false);
  p.text("name", "");
  p.numbers("gains", {}, 0.0, 10.0);
  p.number("group/a", 0.0, 0.0, 2.0);  // group/b is not read
  const auto probs = p.problems();
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("unknown parameter ~group/b"), std::string::npos) << probs[0];
  try {
    p.finish();
    FAIL() << "finish() accepted an unknown key";
  } catch (const hrov::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("test: 1 parameter problem"), std::string::npos)
        << e.what();
  }
}

TEST(ParamLoader, SubtreeAndAllowMarkGroupsKnown) {
  hrov::ParamLoader p(sample(), "test");
  const auto g = p.subtree("group");
  EXPECT_EQ(g.getType(), XmlRpc::XmlRpcValue::TypeStruct);
  p.allow("rate_hz");
  p.allow("count");
  p.allow("enabled");
  p.allow("name");
  p.allow("gains");
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
}

TEST(ParamLoader, BadValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v;
  v["rate_hz"] = 1e308;
  v["nan"] = std::nan("");
  v["count"] = 11;
  v["enabled"] = 1;  // not a boolean
  v["name"] = 3.0;
  v["mode"] = std::string("fast");
  v["gains"].setSize(1);
  v["gains"][0] = -1.0;
  hrov::ParamLoader p(v, "test");
  EXPECT_DOUBLE_EQ(p.number("rate_hz", 20.0, 0.1, 100.0, "Hz"), 20.0);  // the default, and an error
  p.number("nan", 1.0, 0.0, 2.0);
  p.integer("count", 1, 0, 10);
  p.flag("enabled", false);
  p.text("name", "");
  p.choice("mode", "slow", {"slow", "medium"});
  p.numbers("gains", {1.0}, 0.0, 10.0);
  const std::string all = joined(p.problems());
  EXPECT_NE(all.find("~rate_hz = 1e+308 is outside [0.1, 100] Hz"), std::string::npos) << all;
  EXPECT_NE(all.find("~nan = nan is not finite"), std::string::npos) << all;
  EXPECT_NE(all.find("~count = 11 is outside [0, 10]"), std::string::npos) << all;
  EXPECT_NE(all.find("~enabled: expected true or false, got an integer"), std::string::npos) << all;
  EXPECT_NE(all.find("~name: expected a string, got a number"), std::string::npos) << all;
  EXPECT_NE(all.find("~mode = 'fast' is not one of {slow, medium}"), std::string::npos) << all;
  EXPECT_NE(all.find("~gains[0] = -1 is outside [0, 10]"), std::string::npos) << all;
  EXPECT_THROW(p.finish(), hrov::ParamError);
}

TEST(ParamLoader, ListSizeIsChecked) {
  XmlRpc::XmlRpcValue v;
  v["xyz"].setSize(2);
  v["xyz"][0] = 1.0;
  v["xyz"][1] = 2.0;
  hrov::ParamLoader p(v, "test");
  p.numbers("xyz", {0, 0, 0}, -10, 10, 3, 3, "m");
  ASSERT_EQ(p.problems().size(), 1u);
  EXPECT_NE(p.problems()[0].find("~xyz has 2 elements, expected 3"), std::string::npos)
      << p.problems()[0];
}

TEST(ParamLoader, YamlFileTypesAndDuplicateKeys) {
  const std::string f =
      writeTemp("a: 1\nb: 2.5\nc: true\nd: hello\ne: '3'\nl: [1, 2.0]\ng: {h: -4}\n");
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(f), "test", f + ": ");
  EXPECT_EQ(p.integer("a", 0, 0, 9), 1);
  EXPECT_DOUBLE_EQ(p.number("a", 0, 0, 9), 1.0);  // an integer is a number
  EXPECT_DOUBLE_EQ(p.number("b", 0, 0, 9), 2.5);
  EXPECT_TRUE(p.flag("c", false));
  EXPECT_EQ(p.text("d", ""), "hello");
  EXPECT_EQ(p.text("e", ""), "3");  // quoted: a string
  EXPECT_EQ(p.numbers("l", {}, 0, 9).size(), 2u);
  EXPECT_DOUBLE_EQ(p.number("g/h", 0, -9, 9), -4.0);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  std::remove(f.c_str());

  const std::string dup = writeTemp("a: 1\na: 2\n");
  try {
    hrov::ParamLoader::yamlFileToXmlRpc(dup);
    FAIL() << "duplicate key accepted";
  } catch (const hrov::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key 'a'"), std::string::npos) << e.what();
  }
  std::remove(dup.c_str());

  const std::string bad = writeTemp("a: [1, 2\n");
  EXPECT_THROW(hrov::ParamLoader::yamlFileToXmlRpc(bad), hrov::ParamError);
  std::remove(bad.c_str());
  EXPECT_THROW(hrov::ParamLoader::yamlFileToXmlRpc("/nonexistent/x.yaml"), hrov::ParamError);
}

TEST(ParamLoader, EmptyFileHasNoParameters) {
  const std::string f = writeTemp("# nothing\n");
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(f), "test");
  EXPECT_DOUBLE_EQ(p.number("x", 2.0, 0, 9), 2.0);
  EXPECT_TRUE(p.problems().empty());
  std::remove(f.c_str());
}

}  // namespace
