// Bimanual IK: round trips FK -> IK -> FK on seeded random samples, unreachable targets,
// joint limits, configuration errors.
#include "pileplan/grounding/bimanual_ik.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <numbers>
#include <random>
#include <thread>

#include "../common/test_paths.h"
#include "pileplan/error.h"

namespace pileplan::grounding {
namespace {

const std::string kUrdf = test::source_path("examples/robots/armar3_upper_body.urdf");
const std::string kConfig = test::source_path("examples/robots/armar3_upper_body.json");

struct Fixture {
  RobotModel model = RobotModel::from_urdf_file(kUrdf);
  BimanualConfig config = BimanualConfig::from_json_file(kConfig);
};

// Random joint values within the limits at which the links keep their clearance (so that the
// targets they make have a collision-free solution).
Eigen::VectorXd random_within(const BimanualIkSolver& s, std::mt19937& g) {
  Eigen::VectorXd x(s.dof());
  do {
    for (int i = 0; i < s.dof(); ++i)
      x[i] = std::uniform_real_distribution<double>(s.lower_bounds()[i], s.upper_bounds()[i])(g);
  } while (s.clearance() && s.clearance()->closest(x).distance < s.options().min_clearance);
  return x;
}

// Checks a result independently of the solver: joints within limits, and the model's own
// forward kinematics (chains built here) puts the hands on the targets.
void expect_solution(const Fixture& f, const BimanualIkSolver& s, const IkResult& r,
                     const IkTarget& tl, const IkTarget& tr) {
  ASSERT_TRUE(r.feasible) << r.status << " left " << r.left.position << " m " << r.left.orientation
                          << " rad, right " << r.right.position << " m " << r.right.orientation
                          << " rad";
  ASSERT_EQ(r.joint_values.size(), s.dof());
  for (int i = 0; i < s.dof(); ++i) {
    EXPECT_GE(r.joint_values[i], s.lower_bounds()[i]) << r.joint_names[i];
    EXPECT_LE(r.joint_values[i], s.upper_bounds()[i]) << r.joint_names[i];
  }
  // Full joint vector of each chain from the names (held hip joints at 0, their rest value).
  for (bool left : {true, false}) {
    const KinematicChain c =
        f.model.chain("base_link", left ? f.config.left_end_effector : f.config.right_end_effector);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(c.dof());
    for (int k = 0; k < c.dof(); ++k)
      for (std::size_t v = 0; v < r.joint_names.size(); ++v)
        if (r.joint_names[v] == c.joint_names()[static_cast<std::size_t>(k)])
          q[k] = r.joint_values[static_cast<Eigen::Index>(v)];
    const Eigen::Isometry3d t = c.forward(q);
    const IkTarget& want = left ? tl : tr;
    EXPECT_LE((t.translation() - want.position).norm(), 1e-3);
    if (want.kind == IkTarget::Kind::kPose) {
      EXPECT_LE(Eigen::Quaterniond(t.linear()).angularDistance(want.orientation),
                std::numbers::pi / 180);
    }
    if (want.kind == IkTarget::Kind::kPositionAxis) {
      const Eigen::Vector3d axis =
          left ? f.config.left_approach_axis : f.config.right_approach_axis;
      EXPECT_GE((t.linear() * axis.normalized()).dot(want.axis),
                std::cos(std::numbers::pi / 180) - 1e-12);
    }
  }
}

TEST(BimanualIk, VariablesFollowTheHipMode) {
  Fixture f;
  const BimanualIkSolver yaw(f.model, f.config);
  EXPECT_EQ(yaw.dof(), 15);
  EXPECT_EQ(yaw.variable_names().front(), "hip_yaw");
  EXPECT_EQ(yaw.variable_names()[1], "shoulder_1_l");
  EXPECT_EQ(yaw.variable_names().back(), "wrist_2_r");
  IkOptions o;
  o.hip = HipMode::kFull;
  const BimanualIkSolver full(f.model, f.config, o);
  EXPECT_EQ(full.dof(), 17);
  EXPECT_EQ(
      (std::vector<std::string>(full.variable_names().begin(), full.variable_names().begin() + 3)),
      (std::vector<std::string>{"hip_pitch", "hip_roll", "hip_yaw"}));
}

TEST(BimanualIk, PoseRoundTrips15Dof) {
  Fixture f;
  BimanualIkSolver s(f.model, f.config);
  std::mt19937 g(2024);
  for (int k = 0; k < 25; ++k) {
    const Eigen::VectorXd x = random_within(s, g);
    const IkTarget tl = IkTarget::pose(s.left_pose(x)), tr = IkTarget::pose(s.right_pose(x));
    const IkResult r = s.solve(tl, tr);
    expect_solution(f, s, r, tl, tr);
  }
}

TEST(BimanualIk, PoseRoundTrips17Dof) {
  Fixture f;
  IkOptions o;
  o.hip = HipMode::kFull;
  BimanualIkSolver s(f.model, f.config, o);
  std::mt19937 g(77);
  for (int k = 0; k < 15; ++k) {
    const Eigen::VectorXd x = random_within(s, g);
    const IkTarget tl = IkTarget::pose(s.left_pose(x)), tr = IkTarget::pose(s.right_pose(x));
    expect_solution(f, s, s.solve(tl, tr), tl, tr);
  }
}

TEST(BimanualIk, PositionAndApproachAxisRoundTrips) {
  Fixture f;
  BimanualIkSolver s(f.model, f.config);
  std::mt19937 g(5);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd x = random_within(s, g);
    const Eigen::Isometry3d pl = s.left_pose(x), pr = s.right_pose(x);
    // Acting hand at a position, securing hand at a position with its palm axis given.
    const IkTarget tl = IkTarget::position_only(pl.translation());
    const IkTarget tr = IkTarget::position_axis(
        pr.translation(), pr.linear() * f.config.right_approach_axis.normalized());
    const IkResult r = s.solve(tl, tr);
    expect_solution(f, s, r, tl, tr);
    EXPECT_EQ(r.left.orientation, 0.0);
  }
}

TEST(BimanualIk, RestPostureIsPreferred) {
  Fixture f;
  BimanualIkSolver s(f.model, f.config);
  // Position-only targets leave 9 redundant DOF: the targets of the rest posture itself must
  // give the rest posture back, not merely some posture that reaches them.
  Eigen::VectorXd rest = s.rest_posture();
  const IkResult r = s.solve(IkTarget::position_only(s.left_pose(rest).translation()),
                             IkTarget::position_only(s.right_pose(rest).translation()),
                             rest + Eigen::VectorXd::Constant(s.dof(), 0.05));
  ASSERT_TRUE(r.feasible);
  EXPECT_LT((r.joint_values - rest).norm(), 0.02);
}

TEST(BimanualIk, HeldHipJointsStayAtTheirRestValues) {
  Fixture f;
  BimanualConfig c = f.config;
  c.rest_posture = {{"hip_pitch", 0.2}, {"elbow_l", -0.4}, {"hip_roll", 9.0}};  // roll clamped
  BimanualIkSolver s(f.model, c);
  ASSERT_EQ(s.dof(), 15);
  EXPECT_EQ(s.rest_posture()[4], -0.4);  // elbow_l: hip_yaw, then shoulder_1_l ... elbow_l
  const Eigen::VectorXd x = s.rest_posture();
  const KinematicChain chain = f.model.chain("base_link", "tcp_l");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
  q[0] = 0.2;                              // hip_pitch, held
  q[1] = f.model.joint("hip_roll").upper;  // held, clamped into its limit
  q[6] = -0.4;                             // elbow_l
  EXPECT_TRUE(s.left_pose(x).isApprox(chain.forward(q), 1e-12));
  // Solving keeps them there: the result's hand poses follow from the free joints alone.
  const IkResult r = s.solve(IkTarget::position_only(s.left_pose(x).translation()),
                             IkTarget::position_only(s.right_pose(x).translation()));
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.joint_names.front(), "hip_yaw");
  c.rest_posture = {{"knee", 0.0}};
  EXPECT_THROW(BimanualIkSolver(f.model, c), Error);
}

TEST(BimanualIk, SameInputSameOutput) {
  Fixture f;
  BimanualIkSolver s(f.model, f.config);
  std::mt19937 g(9);
  // A target pair on which Ipopt iterates (most are decided at its iteration 0), so that the
  // reuse of Ipopt's objects between solves is exercised.
  IkTarget tl, tr;
  IkResult a;
  for (int k = 0; k < 100 && a.iterations == 0; ++k) {
    const Eigen::VectorXd x = random_within(s, g);
    tl = IkTarget::pose(s.left_pose(x));
    tr = IkTarget::pose(s.right_pose(x));
    a = s.solve(tl, tr);
  }
  ASSERT_GT(a.iterations, 0);
  const IkResult b = s.solve(tl, tr);
  EXPECT_EQ(a.joint_values, b.joint_values);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.restarts, b.restarts);
  // Nor does the answer depend on what the solver solved before.
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd y = random_within(s, g);
    (void)s.solve(IkTarget::position_only(s.left_pose(y).translation()),
                  IkTarget::pose(s.right_pose(y)));
  }
  (void)s.solve(IkTarget::position_only(Eigen::Vector3d(3, 0, 0)), tr);  // infeasible
  EXPECT_EQ(s.solve(tl, tr).joint_values, a.joint_values);
  BimanualIkSolver fresh(f.model, f.config);
  EXPECT_EQ(fresh.solve(tl, tr).joint_values, a.joint_values);
}

// Two solvers on two threads (MUMPS behind pileplan's lock) give the answers one solver gives
// on one thread, iteration for iteration; some targets are out of reach, so that whole runs of
// restarts overlap.
TEST(BimanualIk, SolversOnTwoThreadsAnswerAsOneThreadDoes) {
  if (!mumps_lock_built()) GTEST_SKIP() << "built with -DPILEPLAN_MUMPS_LOCK=OFF";
  Fixture f;
  BimanualIkSolver one(f.model, f.config), a(f.model, f.config), b(f.model, f.config);
  std::mt19937 g(17);
  std::vector<std::pair<IkTarget, IkTarget>> targets;
  for (int k = 0; k < 16; ++k) {
    const Eigen::VectorXd x = random_within(one, g);
    const IkTarget tr = IkTarget::pose(one.right_pose(x));
    targets.emplace_back(k % 4 == 3 ? IkTarget::position_only(Eigen::Vector3d(2.5, 0, 1))
                                    : IkTarget::pose(one.left_pose(x)),
                         tr);
  }
  std::vector<IkResult> expected;
  for (const auto& [l, r] : targets) expected.push_back(one.solve(l, r));
  const std::size_t calls = mumps_locked_calls();
  std::vector<IkResult> got(targets.size());
  auto run = [&](BimanualIkSolver& s, std::size_t first) {
    for (std::size_t i = first; i < targets.size(); i += 2)
      got[i] = s.solve(targets[i].first, targets[i].second);
  };
  std::thread helper(run, std::ref(b), 1);
  run(a, 0);
  helper.join();
  int feasible = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].feasible, expected[i].feasible);
    EXPECT_EQ(got[i].joint_values, expected[i].joint_values);
    EXPECT_EQ(got[i].iterations, expected[i].iterations);
    EXPECT_EQ(got[i].restarts, expected[i].restarts);
    feasible += expected[i].feasible;
  }
  EXPECT_GE(feasible, 8);
  EXPECT_LT(feasible, 16);
  EXPECT_GT(mumps_locked_calls(), calls);  // every call into MUMPS passed the lock
}

TEST(BimanualIk, UnreachableTargetIsInfeasibleWithinLimits) {
  Fixture f;
  IkOptions o;
  o.max_restarts = 3;
  BimanualIkSolver s(f.model, f.config, o);
  // 2 m in front of the robot: the arms reach about 0.7 m from the shoulders.
  const IkTarget far = IkTarget::position_only(Eigen::Vector3d(2.0, 0.3, 1.0));
  const IkTarget ok = IkTarget::position_only(s.right_pose(s.rest_posture()).translation());
  const IkResult r = s.solve(far, ok);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.restarts, o.max_restarts);  // all starts tried, then given up
  EXPECT_GT(r.left.position, 1.0);
  EXPECT_GT(r.iterations, 0);
  ASSERT_EQ(r.joint_values.size(), s.dof());
  for (int i = 0; i < s.dof(); ++i) {
    EXPECT_GE(r.joint_values[i], s.lower_bounds()[i]);
    EXPECT_LE(r.joint_values[i], s.upper_bounds()[i]);
  }
  // The best attempt still stretches towards the target: closer than the rest posture is.
  EXPECT_LT(r.left.position, (s.left_pose(s.rest_posture()).translation() - far.position).norm());
}

TEST(BimanualIk, OrientationOutOfReachIsInfeasible) {
  Fixture f;
  IkOptions o;
  o.max_restarts = 2;
  BimanualIkSolver s(f.model, f.config, o);
  // A reachable position, but the left hand pointing straight back at the robot.
  const Eigen::Vector3d p = s.left_pose(s.rest_posture()).translation();
  const Eigen::Quaterniond back(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  const IkResult r = s.solve(IkTarget::pose(p, back),
                             IkTarget::position_only(s.right_pose(s.rest_posture()).translation()));
  EXPECT_FALSE(r.feasible);
  EXPECT_GT(r.left.orientation, std::numbers::pi / 180);
}

TEST(BimanualIk, ToleranceIsConfigurable) {
  Fixture f;
  IkOptions o;
  o.position_tolerance = 0.05;
  o.max_restarts = 0;
  BimanualIkSolver s(f.model, f.config, o);
  const Eigen::Vector3d pl = s.left_pose(s.rest_posture()).translation();
  const Eigen::Vector3d pr = s.right_pose(s.rest_posture()).translation();
  // Just out of reach by a few centimetres along the arm: within 5 cm, not within 1 mm.
  const Eigen::Vector3d shoulder(0.123, 0.232, 1.375);
  const Eigen::Vector3d dir = (pl - shoulder).normalized();
  double reach = (pl - shoulder).norm();
  IkResult r;
  // Find the longest reachable distance along that ray with the tight default tolerance.
  IkOptions few;
  few.max_restarts = 5;
  BimanualIkSolver tight(f.model, f.config, few);
  for (double d = reach; d < 1.2; d += 0.02) {
    if (!tight.solve(IkTarget::position_only(shoulder + d * dir), IkTarget::position_only(pr))
             .feasible)
      break;
    reach = d;
  }
  const IkTarget beyond = IkTarget::position_only(shoulder + (reach + 0.03) * dir);
  EXPECT_FALSE(tight.solve(beyond, IkTarget::position_only(pr)).feasible);
  r = s.solve(beyond, IkTarget::position_only(pr));
  EXPECT_TRUE(r.feasible) << r.left.position;
  EXPECT_GT(r.left.position, 1e-3);
}

TEST(BimanualIk, TargetFrameThatDoesNotExistIsRejected) {
  Fixture f;
  BimanualConfig c = f.config;
  c.left_end_effector = "tcp_left_typo";
  try {
    BimanualIkSolver s(f.model, c);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("left_end_effector 'tcp_left_typo' is not a link"), std::string::npos)
        << what;
  }
  c = f.config;
  c.hip_yaw = "hip_twist";
  EXPECT_THROW(BimanualIkSolver(f.model, c), Error);
  c = f.config;
  c.hip_yaw = "elbow_l";  // a joint, but not on both chains
  EXPECT_THROW(BimanualIkSolver(f.model, c), Error);
}

TEST(BimanualIk, BadTargetsAndOptionsAreRejected) {
  Fixture f;
  BimanualIkSolver s(f.model, f.config);
  const IkTarget nan = IkTarget::position_only(Eigen::Vector3d(std::nan(""), 0, 1));
  const IkTarget ok = IkTarget::position_only(Eigen::Vector3d(0.5, -0.3, 1.0));
  EXPECT_THROW(s.solve(nan, ok), Error);
  EXPECT_THROW(s.solve(ok, ok, Eigen::VectorXd::Zero(3)), Error);
  IkOptions o;
  o.position_tolerance = 0;
  EXPECT_THROW(BimanualIkSolver(f.model, f.config, o), Error);
  o = {};
  o.ipopt_options["no_such_ipopt_option"] = "x";
  EXPECT_THROW(BimanualIkSolver(f.model, f.config, o), Error);
  o.ipopt_options = {{"max_iter", "many"}};
  EXPECT_THROW(BimanualIkSolver(f.model, f.config, o), Error);
  o.ipopt_options = {{"tol", "1e-6"}, {"max_iter", "30"}, {"mu_strategy", "adaptive"}};
  EXPECT_NO_THROW(BimanualIkSolver(f.model, f.config, o));
}

TEST(BimanualConfig, ReadsStrictJson) {
  const BimanualConfig c = BimanualConfig::from_json_file(kConfig);
  EXPECT_EQ(c.base_frame, "base_link");
  EXPECT_EQ(c.left_end_effector, "tcp_l");
  EXPECT_EQ(c.hip_pitch, "hip_pitch");
  EXPECT_EQ(BimanualConfig::default_path_for("a/b/robot.urdf"), "a/b/robot.json");
  const std::string good = R"({"base_frame": "b", "left_end_effector": "l",
    "right_end_effector": "r", "hip": {"yaw": "y"}, "rest_posture": {"elbow_l": -0.5}})";
  const BimanualConfig g = BimanualConfig::from_json_string(good, "good.json");
  EXPECT_EQ(g.hip_yaw, "y");
  EXPECT_TRUE(g.hip_pitch.empty());
  EXPECT_EQ(g.rest_posture.at("elbow_l"), -0.5);
  try {
    (void)BimanualConfig::from_json_string(
        R"({"base_frame": "b", "left_end_effector": "l", "right_end_effector": "r",
            "hip": {"yaw": "y"}, "left_hand": "x"})",
        "extra.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("extra.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("left_hand"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      (void)BimanualConfig::from_json_string(
          R"({"base_frame": "b", "left_end_effector": "l", "hip": {"yaw": "y"}})", "missing.json"),
      Error);
  EXPECT_EQ(hip_mode_from_string("full"), HipMode::kFull);
  EXPECT_THROW(hip_mode_from_string("pitch"), Error);
}

}  // namespace
}  // namespace pileplan::grounding

// Ipopt's calls to its CPU timer bind to pileplan's, which reads the wall clock: a sleep
// advances it (it would not advance Ipopt's own, a getrusage reading), and system time is 0.
TEST(IpoptOverheads, IpoptsCpuTimerIsPileplansWallClock) {
  if (!pileplan::grounding::ipopt_wall_timers())
    GTEST_SKIP() << "built with -DPILEPLAN_IPOPT_WALL_TIMERS=OFF";
  using Timer = double (*)();
  void* ipopt = dlopen("libipopt.so.1", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(ipopt, nullptr) << "the test links Ipopt through the IK solver";
  const auto own = reinterpret_cast<Timer>(dlsym(ipopt, "_ZN5Ipopt7CpuTimeEv"));
  const auto bound = reinterpret_cast<Timer>(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv"));
  const auto sys = reinterpret_cast<Timer>(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7SysTimeEv"));
  ASSERT_NE(own, nullptr);
  ASSERT_NE(bound, nullptr);
  ASSERT_NE(sys, nullptr);
  EXPECT_NE(own, bound);
  const double wall = bound(), cpu = own();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_GE(bound() - wall, 0.05);
  EXPECT_LT(own() - cpu, 0.03);
  EXPECT_EQ(sys(), 0.0);
  dlclose(ipopt);
}

// MUMPS' calls to its save-size routine bind to pileplan's (a MUMPS 5.5 build), which reports
// size 0 without walking the structure; the IK tests above solve through it.
TEST(IpoptOverheads, MumpsSaveSizesAreNotComputed) {
  if (!pileplan::grounding::mumps_save_sizes_skipped())
    GTEST_SKIP() << "built with -DPILEPLAN_MUMPS_NO_SAVE_SIZES=OFF";
  const char* name = "__dmumps_save_restore_MOD_dmumps_compute_memory_save";
  void* mumps = dlopen("libdmumps_seq-5.5.so", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(mumps, nullptr) << "the test links MUMPS 5.5 through Ipopt";
  using Sizes = void (*)(void*, std::int64_t*, std::int64_t*);
  const auto own = reinterpret_cast<Sizes>(dlsym(mumps, name));
  const auto bound = reinterpret_cast<Sizes>(dlsym(RTLD_DEFAULT, name));
  ASSERT_NE(own, nullptr);
  ASSERT_NE(bound, nullptr);
  ASSERT_NE(own, bound);  // MUMPS's own would need a real instance
  std::int64_t file = -1, structure = -1;
  bound(nullptr, &file, &structure);
  EXPECT_EQ(file, 0);
  EXPECT_EQ(structure, 0);
  dlclose(mumps);
}

// Ipopt's calls into MUMPS bind to pileplan's dmumps_c, which takes a lock around MUMPS's own
// (MUMPS is not thread-safe); the solves above went through it.
TEST(IpoptOverheads, IpoptsCallsIntoMumpsTakePileplansLock) {
  if (!pileplan::grounding::mumps_lock_built())
    GTEST_SKIP() << "built with -DPILEPLAN_MUMPS_LOCK=OFF";
  void* mumps = dlopen("libdmumps_seq-5.5.so", RTLD_NOW | RTLD_NOLOAD);
  if (!mumps) mumps = dlopen("libdmumps_seq.so", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(mumps, nullptr) << "the test links MUMPS through Ipopt";
  const void* own = dlsym(mumps, "dmumps_c");
  const void* bound = dlsym(RTLD_DEFAULT, "dmumps_c");
  ASSERT_NE(own, nullptr);
  ASSERT_NE(bound, nullptr);
  EXPECT_NE(own, bound);
  const std::size_t before = pileplan::grounding::mumps_locked_calls();
  {
    pileplan::grounding::Fixture f;
    pileplan::grounding::BimanualIkSolver s(f.model, f.config);
    const Eigen::VectorXd x = s.rest_posture();
    (void)s.solve(pileplan::grounding::IkTarget::position_only(Eigen::Vector3d(2.5, 0, 1)),
                  pileplan::grounding::IkTarget::pose(s.right_pose(x)));
  }
  EXPECT_GT(pileplan::grounding::mumps_locked_calls(), before);
  dlclose(mumps);
}
