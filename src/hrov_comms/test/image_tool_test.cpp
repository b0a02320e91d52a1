// Command-line tools vq_codec and debt_codec: exit codes and round trips.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {
int run(const std::string& cmd) {
  const int rc = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
const std::string kVq = HROV_VQ_CODEC_EXE;
const std::string kDebt = HROV_DEBT_CODEC_EXE;
const std::string kCb = std::string(" --codebook ") + HROV_COMMS_VQ_CODEBOOK_FILE;
}  // namespace

TEST(ImageTools, VqCodecRoundTrip) {
  const std::string d = ::testing::TempDir();
  ASSERT_EQ(run(kVq + " synth " + d + "/s.png --seed 4"), 0);
  ASSERT_EQ(run(kVq + " encode " + d + "/s.png " + d + "/s.bin" + kCb), 0);
  ASSERT_EQ(run(kVq + " decode " + d + "/s.bin " + d + "/s_out.png" + kCb), 0);
  EXPECT_EQ(run(kVq + " info" + kCb), 0);
  EXPECT_EQ(run(kVq + " frobnicate"), 2);
  EXPECT_EQ(run(kVq + " encode " + d + "/missing.png " + d + "/x.bin" + kCb), 1);
  std::ofstream(d + "/junk.bin") << "junk";
  EXPECT_EQ(run(kVq + " decode " + d + "/junk.bin " + d + "/x.png" + kCb), 1);
}

TEST(ImageTools, DebtCodecRoundTrip) {
  const std::string d = ::testing::TempDir();
  ASSERT_EQ(run(kDebt + " synth " + d + "/c.png --seed 2"), 0);
  ASSERT_EQ(run(kDebt + " encode " + d + "/c.png " + d +
                "/c.bin --ratio 500 --roi 100,100,300,200 --roi-shift 4"),
            0);
  std::ifstream f(d + "/c.bin", std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(f.tellg()), 768L * 492 / 500);
  ASSERT_EQ(run(kDebt + " decode " + d + "/c.bin " + d + "/c_out.png --truncate 300"), 0);
  EXPECT_EQ(run(kDebt + " psnr " + d + "/c.png " + d + "/c_out.png"), 0);
  EXPECT_EQ(run(kDebt + " encode " + d + "/c.png " + d + "/c.bin"), 2);  // no budget
  EXPECT_EQ(run(kDebt + " encode " + d + "/c.png " + d + "/c.bin --ratio 10 --roi-shift 3"), 2);
  EXPECT_EQ(run(kDebt + " encode " + d + "/c.png " + d + "/c.bin --bytes 5"), 1);  // too small
  std::ofstream(d + "/junk.bin") << "junkjunkjunk";
  EXPECT_EQ(run(kDebt + " decode " + d + "/junk.bin " + d + "/x.png"), 1);
}
