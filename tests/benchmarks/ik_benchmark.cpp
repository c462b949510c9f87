// Bimanual IK benchmark: 1000 reachable target pairs made by forward kinematics of seeded
// random joint values within the limits, each solved from the same fixed seed configuration
// (the rest posture). Reports success rate, median and 90th percentile time per pair, for
// pileplan's solver (15 and 17 DOF) and for a baseline measured in the same run: KDL's
// ChainIkSolverPos_NR_JL per 7-DOF arm, with the hip fixed at the sample's own values.
// Success is judged the same way for both: each hand within 1 mm and 1 deg, by pileplan's FK.
// With clearance (the default) a solution must also keep 1 cm between links that can meet and,
// with `pile:1`, from a table and a 10-object pile in front of the robot
// (tests/data/scenes/ik_pile_of_ten.json). Not every target pair has such a solution (random
// joint values put hands into the pile or arms into each other): `has_one_pct` counts the pairs
// whose own sample is clear, or for which a solve with 300 restarts (another seed) finds a clear
// solution; `success_of_has_one_pct` is the success rate among those.
//
//   build-ik/tests/benchmarks/ik_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <map>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/scene.h"

namespace {

using namespace pileplan::grounding;

// PILEPLAN_IK_BENCH_SAMPLES overrides the number of target pairs (for quick looks).
int samples_wanted() {
  const char* env = std::getenv("PILEPLAN_IK_BENCH_SAMPLES");
  return env ? std::max(1, std::atoi(env)) : 1000;
}
constexpr std::uint64_t kSeed = 20181;
// PILEPLAN_IK_BENCH_MAX_RESTARTS overrides the solver's random restarts (not the judge's): 0
// measures what the repair or the constrained solve alone makes of the first start's answer.
int max_restarts(int fallback) {
  const char* env = std::getenv("PILEPLAN_IK_BENCH_MAX_RESTARTS");
  return env ? std::max(0, std::atoi(env)) : fallback;
}

const RobotModel& model() {
  static const RobotModel m =
      RobotModel::from_urdf_file(PILEPLAN_SOURCE_DIR "/examples/robots/armar3_upper_body.urdf");
  return m;
}
const BimanualConfig& config() {
  static const BimanualConfig c =
      BimanualConfig::from_json_file(PILEPLAN_SOURCE_DIR "/examples/robots/armar3_upper_body.json");
  return c;
}

struct Sample {
  Eigen::VectorXd x;  // the joint values the targets were made from (solver variable order)
  Eigen::Isometry3d left, right;
};

std::vector<Sample> make_samples(const BimanualIkSolver& s) {
  std::mt19937_64 g(kSeed);
  std::vector<Sample> out;
  for (int k = 0, n = samples_wanted(); k < n; ++k) {
    Sample smp;
    smp.x.resize(s.dof());
    for (int i = 0; i < s.dof(); ++i)
      smp.x[i] =
          std::uniform_real_distribution<double>(s.lower_bounds()[i], s.upper_bounds()[i])(g);
    smp.left = s.left_pose(smp.x);
    smp.right = s.right_pose(smp.x);
    out.push_back(smp);
  }
  return out;
}

bool within(const Eigen::Isometry3d& got, const Eigen::Isometry3d& want) {
  return (got.translation() - want.translation()).norm() <= 1e-3 &&
         Eigen::Quaterniond(got.linear()).angularDistance(Eigen::Quaterniond(want.linear())) <=
             std::numbers::pi / 180;
}

// Wall-clock and CPU time of this thread, in ms: on a loaded machine the wall clock also counts
// the time the solver waited for a core.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpu_ms();
  static double cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
  double wall_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall)
        .count();
  }
  double cpu_elapsed_ms() const { return cpu_ms() - cpu; }
};

void report(benchmark::State& state, std::vector<double> ms, std::vector<double> cpu, int ok,
            double restarts, double iterations) {
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  const auto n = static_cast<double>(ms.size());
  const auto p90 = static_cast<std::size_t>(0.9 * n);
  state.counters["success_pct"] = 100.0 * ok / n;
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[p90];
  state.counters["median_cpu_ms"] = cpu[cpu.size() / 2];
  state.counters["p90_cpu_ms"] = cpu[p90];
  double total_cpu = 0;
  for (double c : cpu) total_cpu += c;
  state.counters["mean_cpu_ms"] = total_cpu / n;
  state.counters["mean_restarts"] = restarts / n;
  state.counters["mean_ipopt_iter"] = iterations / n;
}

std::vector<ClearanceObstacle> pile_obstacles() {
  std::vector<ClearanceObstacle> out;
  // The robot's base is the scene's origin; the pile lies in front of it.
  for (const Object& o :
       load_scene(PILEPLAN_SOURCE_DIR "/tests/data/scenes/ik_pile_of_ten.json").objects)
    out.push_back({o, {}});
  return out;
}

// Whether a clear solution exists, by the judge's 300-restart search, per (DOF, seed
// iterations, obstacles) and sample: rows that differ only in the clearance method share it,
// so that they are judged on the same pairs by the same search (and it runs once).
std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t, std::size_t>, bool>& judged() {
  static std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t, std::size_t>, bool> m;
  return m;
}

// Args: DOF (15 or 17), Levenberg-Marquardt seed iterations (0: Ipopt alone), clearance (0:
// off, the paper's reach-only check; 1: on), obstacles (0: none; 1: table and pile), clearance
// method (0: repair, 1: constraints).
void BM_PileplanBimanualIk(benchmark::State& state) {
  IkOptions o;
  o.hip = state.range(0) == 17 ? HipMode::kFull : HipMode::kYaw;
  if (state.range(1) >= 0) o.seed_iterations = static_cast<int>(state.range(1));
  o.avoid_collisions = state.range(2) != 0;
  o.clearance_method = state.range(4) ? ClearanceMethod::kConstraints : ClearanceMethod::kRepair;
  IkOptions solver_options = o;
  solver_options.max_restarts = max_restarts(o.max_restarts);
  BimanualIkSolver solver(model(), config(), solver_options);
  // The judge of clearance, the same whether the solver checks it or not, and for both methods.
  IkOptions judge_options = o;
  judge_options.avoid_collisions = true;
  judge_options.clearance_method = ClearanceMethod::kRepair;
  judge_options.max_restarts = 300;
  judge_options.seed = 7;
  BimanualIkSolver judge(model(), config(), judge_options);
  if (state.range(3)) {
    solver.set_obstacles(pile_obstacles());
    judge.set_obstacles(pile_obstacles());
  }
  auto clear = [&](const Eigen::VectorXd& x) {
    return judge.clearance()->closest(x).distance >= judge_options.min_clearance;
  };
  const std::vector<Sample> samples = make_samples(solver);
  for (auto _ : state) {
    std::vector<double> ms, cpu, cpu_ok;
    int ok = 0, has_one = 0, ok_of_has_one = 0;
    double restarts = 0, iterations = 0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& smp = samples[k];
      const Stopwatch sw;
      const IkResult r = solver.solve(IkTarget::pose(smp.left), IkTarget::pose(smp.right));
      ms.push_back(sw.wall_ms());
      cpu.push_back(sw.cpu_elapsed_ms());
      // Verified independently of the solver's own verdict.
      const bool reached = r.feasible && within(solver.left_pose(r.joint_values), smp.left) &&
                           within(solver.right_pose(r.joint_values), smp.right);
      const bool good = reached && clear(r.joint_values);
      ok += good;
      if (good) cpu_ok.push_back(cpu.back());
      bool exists = good || clear(smp.x);
      if (!exists) {
        const auto key = std::tuple{state.range(0), state.range(1), state.range(3), k};
        auto it = judged().find(key);
        if (it == judged().end()) {
          const IkResult j = judge.solve(IkTarget::pose(smp.left), IkTarget::pose(smp.right));
          it = judged().emplace(key, j.feasible && clear(j.joint_values)).first;
        }
        exists = it->second;
      }
      has_one += exists;
      ok_of_has_one += good && exists;
      restarts += r.restarts;
      iterations += r.iterations;
    }
    report(state, ms, cpu, ok, restarts, iterations);
    state.counters["has_one_pct"] = 100.0 * has_one / static_cast<double>(samples.size());
    state.counters["success_of_has_one_pct"] = 100.0 * ok_of_has_one / std::max(1, has_one);
    // The time of the pairs solved alone (the p90 of all pairs is mostly that of the pairs
    // without a clear solution, which run through every restart).
    std::sort(cpu_ok.begin(), cpu_ok.end());
    if (!cpu_ok.empty()) {
      state.counters["median_cpu_solved_ms"] = cpu_ok[cpu_ok.size() / 2];
      state.counters["p90_cpu_solved_ms"] =
          cpu_ok[static_cast<std::size_t>(0.9 * static_cast<double>(cpu_ok.size()))];
    }
  }
}
BENCHMARK(BM_PileplanBimanualIk)
    ->ArgNames({"dof", "seed_iter", "clearance", "pile", "method"})
    ->Args({15, -1, 1, 0, 0})  // the defaults, no obstacles
    ->Args({15, -1, 1, 0, 1})  // the same with the constrained formulation
    ->Args({15, -1, 1, 1, 0})  // the defaults, table and pile
    ->Args({15, -1, 1, 1, 1})  // the same with the constrained formulation
    ->Args({15, -1, 0, 1, 0})  // reach only (the paper's check), judged with the pile
    ->Args({17, -1, 1, 1, 0})
    ->Args({15, 0, 1, 0, 0})  // Ipopt alone from every start, for comparison
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// --- Baseline: KDL per arm, hip fixed --------------------------------------------------------

KDL::Frame to_kdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                  r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

// The KDL chain from the base to an end effector with the given joints fixed at given values;
// built from the model's joints (origin, axis), independently of pileplan's chain code.
KDL::Chain kdl_chain(const std::string& tip, const std::map<std::string, double>& fixed,
                     std::vector<std::string>& free_joints) {
  std::vector<const RobotJoint*> path;
  for (std::string link = tip; link != config().base_frame;) {
    const RobotJoint* up = nullptr;
    for (const auto& j : model().joints())
      if (j.child_link == link) up = &j;
    path.push_back(up);
    link = up->parent_link;
  }
  std::reverse(path.begin(), path.end());
  KDL::Chain c;
  free_joints.clear();
  for (const RobotJoint* j : path) {
    auto it = fixed.find(j->name);
    if (!j->movable() || it != fixed.end()) {
      c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                to_kdl(j->transform(it == fixed.end() ? 0.0 : it->second))));
    } else {
      c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(j->origin)));
      c.addSegment(KDL::Segment(
          KDL::Joint(j->name, KDL::Vector::Zero(),
                     KDL::Vector(j->axis.x(), j->axis.y(), j->axis.z()), KDL::Joint::RotAxis),
          KDL::Frame::Identity()));
      free_joints.push_back(j->name);
    }
  }
  return c;
}

void BM_KdlPerArmHipFixed(benchmark::State& state) {
  // The same targets as BM_PileplanBimanualIk/15 (the same seed and variable space).
  BimanualIkSolver yaw(model(), config());
  const std::vector<Sample> samples = make_samples(yaw);
  const auto& names = yaw.variable_names();
  for (auto _ : state) {
    std::vector<double> ms, cpu;
    int ok = 0, arms_ok = 0;
    for (const Sample& smp : samples) {
      const std::map<std::string, double> hip = {
          {config().hip_pitch, 0.0}, {config().hip_roll, 0.0}, {names[0], smp.x[0]}};
      bool both = true;
      double elapsed = 0, elapsed_cpu = 0;
      for (const Eigen::Isometry3d* target : {&smp.left, &smp.right}) {
        const bool left = target == &smp.left;
        // Set-up (chain with this sample's hip, solvers) is not timed.
        std::vector<std::string> free;
        const KDL::Chain chain =
            kdl_chain(left ? config().left_end_effector : config().right_end_effector, hip, free);
        const unsigned n = chain.getNrOfJoints();
        KDL::JntArray lo(n), hi(n), seed(n), q(n);
        for (unsigned i = 0; i < n; ++i) {
          const RobotJoint& j = model().joint(free[i]);
          lo(i) = j.lower;
          hi(i) = j.upper;
          seed(i) = std::clamp(0.0, j.lower, j.upper);  // the rest posture, as for pileplan
        }
        KDL::ChainFkSolverPos_recursive fk(chain);
        // The KDL chain must reproduce the target at the sample's own joint values.
        KDL::JntArray q_true(n);
        for (unsigned i = 0; i < n; ++i)
          q_true(i) = smp.x[std::find(names.begin(), names.end(), free[i]) - names.begin()];
        KDL::Frame f_true;
        fk.JntToCart(q_true, f_true);
        if (!KDL::Equal(f_true, to_kdl(*target), 1e-9)) {
          state.SkipWithError("the KDL chain does not match pileplan's model");
          return;
        }
        KDL::ChainIkSolverVel_pinv vel(chain);
        KDL::ChainIkSolverPos_NR_JL ik(chain, lo, hi, fk, vel, 100, 1e-6);
        const KDL::Frame goal = to_kdl(*target);
        const Stopwatch sw;
        ik.CartToJnt(seed, goal, q);
        elapsed += sw.wall_ms();
        elapsed_cpu += sw.cpu_elapsed_ms();
        // Judged with pileplan's FK on the full joint vector.
        Eigen::VectorXd x = smp.x;
        for (unsigned i = 0; i < n; ++i)
          x[std::find(names.begin(), names.end(), free[i]) - names.begin()] = q(i);
        const bool arm_ok = within(left ? yaw.left_pose(x) : yaw.right_pose(x), *target);
        arms_ok += arm_ok;
        both = both && arm_ok;
      }
      ms.push_back(elapsed);
      cpu.push_back(elapsed_cpu);
      ok += both;
    }
    report(state, ms, cpu, ok, 0, 0);
    state.counters["per_arm_success_pct"] = 50.0 * arms_ok / static_cast<double>(samples.size());
  }
}
BENCHMARK(BM_KdlPerArmHipFixed)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
