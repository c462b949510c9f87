// pileplan render as a user runs it: the file it writes, exit codes for bad options.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../common/run_cli.h"
#include "pileplan/exit_codes.h"

using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

const std::string kSmall = " --width 64 --height 48 --fx 50 --fy 50 ";

std::string scene() {
  return source_path("examples/scenes/fig1_coffee_filters.json");
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RenderCli, WritesAnOrganisedPcd) {
  const std::string out = ::testing::TempDir() + "render_cli.pcd";
  std::remove(out.c_str());
  const auto r = run_cli("render " + scene() + " --camera \"-0.2 -0.05 1.5 0.6 -0.05 0.9\"" +
                             kSmall + "--seed 7 -o " + out,
                         "render_ok");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = slurp(out);
  EXPECT_TRUE(doc.starts_with("# .PCD v0.7"));
  EXPECT_NE(doc.find("\nWIDTH 64\nHEIGHT 48\n"), std::string::npos);
  EXPECT_NE(doc.find("\nPOINTS 3072\nDATA ascii\n"), std::string::npos);
  EXPECT_NE(r.out.find("64x48"), std::string::npos);
  // Same options, same file; --binary writes binary data.
  const std::string again = ::testing::TempDir() + "render_cli_again.pcd";
  ASSERT_EQ(run_cli("render " + scene() + " --camera \"-0.2 -0.05 1.5 0.6 -0.05 0.9\"" + kSmall +
                        "--seed 7 -o " + again,
                    "render_again")
                .exit_code,
            0);
  EXPECT_EQ(slurp(again), doc);
  const std::string bin = ::testing::TempDir() + "render_cli_bin.pcd";
  ASSERT_EQ(run_cli("render " + scene() + " --camera \"-0.2 -0.05 1.5 0.6 -0.05 0.9\"" + kSmall +
                        "--no-noise --binary -o " + bin,
                    "render_bin")
                .exit_code,
            0);
  EXPECT_NE(slurp(bin).find("\nDATA binary\n"), std::string::npos);
}

TEST(RenderCli, RejectsBadCameraAndMissingScene) {
  const std::string out = ::testing::TempDir() + "render_bad.pcd";
  for (const char* camera : {"\"1 2 3\"", "\"a b c d e f\"", "\"0 0 1 0 0 nan\"", "\"1 1 1 1 1 1\"",
                             "\"0 0 1 0 0 0 7\""}) {
    const auto r =
        run_cli("render " + scene() + " --camera " + camera + kSmall + "-o " + out, "render_bad");
    EXPECT_EQ(r.exit_code, pileplan::kExitUsage) << camera << ": " << r.err;
  }
  const auto missing = run_cli("render " + scene() + kSmall + "-o " + out, "render_nocam");
  EXPECT_EQ(missing.exit_code, pileplan::kExitUsage);
  const auto r =
      run_cli("render /no/such/scene.json --camera \"0 0 1 0 0 0\"" + kSmall + "-o " + out,
              "render_noscene");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError) << r.err;
  EXPECT_NE(r.err.find("/no/such/scene.json"), std::string::npos);
  const auto w =
      run_cli("render " + scene() + " --camera \"0 0 2 0 0 0\"" + kSmall + "-o /no/such/dir/c.pcd",
              "render_nowrite");
  EXPECT_EQ(w.exit_code, pileplan::kExitInputError) << w.err;
  EXPECT_NE(w.err.find("/no/such/dir/c.pcd"), std::string::npos);
}
