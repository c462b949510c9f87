// A pile at rest stays at rest: the three cases the solver settings were chosen for
// (docs/simulation.md), each run for 10 s of simulated time.
#include <gtest/gtest.h>

#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/rest_check.h"
#include "stability_scenes.h"

namespace {

using namespace pileplan::grounding;

void expect_still_for_10_s(const Scene& scene) {
  PhysicsWorld world(scene);
  const auto motion = run_and_track(world, 10);
  EXPECT_NEAR(world.time(), 10, 1e-9);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_LT(motion[i].distance, 0.002) << scene.objects[i].id;
    EXPECT_LT(motion[i].angle_deg, 2.0) << scene.objects[i].id;
  }
}

}  // namespace

TEST(Stability, TwoBoxStackStaysFor10s) {
  expect_still_for_10_s(pileplan::test::two_box_stack());
}

TEST(Stability, PlankOnTwoPillarsStaysFor10s) {
  expect_still_for_10_s(pileplan::test::plank_on_pillars());
}

TEST(Stability, BoardLeaningOnAWallStaysFor10s) {
  expect_still_for_10_s(pileplan::test::board_leaning_on_wall());
}

// The same board with Bullet's defaults (one friction direction, 10 iterations, 1/60 s,
// 4 cm margins) slides down: the settings are what keeps it up, not the scene.
TEST(Stability, TheBoardFallsWithBulletsDefaults) {
  PhysicsParams p;
  p.time_step = 1.0 / 60;
  p.solver_iterations = 10;
  p.friction = 0.25;
  p.collision_margin = 0.04;
  p.two_friction_directions = false;
  p.friction_direction_caching = false;
  p.warm_starting_factor = 0.85;
  p.cylinder_sides = 0;
  PhysicsWorld world(pileplan::test::board_leaning_on_wall(), p);
  const auto motion = run_and_track(world, 10);
  EXPECT_GT(motion[2].angle_deg, 5);
}
