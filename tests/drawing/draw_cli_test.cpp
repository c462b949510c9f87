// pileplan draw as a user runs it: the picture it writes, exit codes for bad options.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/run_cli.h"
#include "pileplan/exit_codes.h"
#include "png_pixels.h"

using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

std::string fig1() {
  return source_path("examples/scenes/fig1_coffee_filters.json");
}

}  // namespace

TEST(DrawCli, WritesAPictureOfTheAskedSize) {
  const std::string out = ::testing::TempDir() + "draw_cli.png";
  std::remove(out.c_str());
  const auto r = run_cli("draw " + fig1() + " --size 320x240 --labels -o " + out, "draw_ok");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("320x240"), std::string::npos);
  const auto bytes = pileplan::test::read_bytes(out);
  const pileplan::test::Picture pic(bytes);
  EXPECT_EQ(pic.width(), 320);
  EXPECT_EQ(pic.height(), 240);
  // Not blank: the default camera has the pile in view, in colour.
  int coloured = 0;
  for (const auto& p : pic.pixels()) coloured += pileplan::test::saturation(p) > 0.3;
  EXPECT_GT(coloured, 320 * 240 / 20);
  // Same options, same bytes; another camera, another picture.
  const std::string again = ::testing::TempDir() + "draw_cli_again.png";
  ASSERT_EQ(
      run_cli("draw " + fig1() + " --size 320x240 --labels -o " + again, "draw_again").exit_code,
      0);
  EXPECT_EQ(pileplan::test::read_bytes(again), bytes);
  const std::string cam = ::testing::TempDir() + "draw_cli_cam.png";
  ASSERT_EQ(run_cli("draw " + fig1() +
                        " --size 320x240 --camera \"0 -1 1.6 0.6 0 0.9\" --fov 50 -o " + cam,
                    "draw_cam")
                .exit_code,
            0);
  EXPECT_NE(pileplan::test::read_bytes(cam), bytes);
}

TEST(DrawCli, RejectsBadOptionsAndUnwritableOutput) {
  const std::string out = ::testing::TempDir() + "draw_bad.png";
  std::remove(out.c_str());
  EXPECT_EQ(run_cli("draw " + fig1() + " --camera \"1 2 3\" -o " + out, "draw_cam3").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(run_cli("draw " + fig1() + " --size 100 -o " + out, "draw_size").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(run_cli("draw " + fig1() + " --size 4x4 -o " + out, "draw_tiny").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(run_cli("draw " + fig1(), "draw_no_out").exit_code, pileplan::kExitUsage);
  const auto missing = run_cli("draw no_such_scene.json -o " + out, "draw_missing");
  EXPECT_EQ(missing.exit_code, pileplan::kExitInputError);
  EXPECT_NE(missing.err.find("no_such_scene.json"), std::string::npos);
  // The eye inside the table.
  const auto inside =
      run_cli("draw " + fig1() + " --camera \"0.8 0 0.78 0.6 0 0.9\" -o " + out, "draw_inside");
  EXPECT_EQ(inside.exit_code, pileplan::kExitInputError);
  EXPECT_NE(inside.err.find("inside object \"table\""), std::string::npos) << inside.err;
  const std::string nowhere = ::testing::TempDir() + "no_such_dir/draw.png";
  const auto unwritable = run_cli("draw " + fig1() + " -o " + nowhere, "draw_unwritable");
  EXPECT_EQ(unwritable.exit_code, pileplan::kExitInputError);
  EXPECT_NE(unwritable.err.find(nowhere), std::string::npos) << unwritable.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}
