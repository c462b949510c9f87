// Zhu-Givan and RHW landmarks and the landmark-count heuristic on hand-made tasks whose
// landmarks and orderings are known, and the path dependence of what counts as reached.
#include <gtest/gtest.h>

#include <algorithm>

#include "pileplan/planner/planner.h"
#include "search/landmark_count_heuristic.h"
#include "search/state_registry.h"
#include "task_builder.h"

namespace pileplan::planner {
namespace {

using search::kInfinity;
using search::LandmarkCountHeuristic;
using search::LandmarkGenerator;
using test::TaskBuilder;

// A package goes from A to B in a truck: load at A, drive, unload at B. A second truck can
// drive too but is never needed. (at-p-B) needs (in-p-t) needs (at-t-A) and (at-p-A).
GroundTask delivery() {
  TaskBuilder b;
  b.init({"at-p-A", "at-t-A", "at-u-A"}).goal({"at-p-B"});
  b.op("load", {"at-p-A", "at-t-A"}, {"in-p-t"}, {"at-p-A"});
  b.op("drive-AB", {"at-t-A"}, {"at-t-B"}, {"at-t-A"});
  b.op("drive-BA", {"at-t-B"}, {"at-t-A"}, {"at-t-B"});
  b.op("unload", {"in-p-t", "at-t-B"}, {"at-p-B"}, {"in-p-t"});
  b.op("drive-u", {"at-u-A"}, {"at-u-B"}, {"at-u-A"});
  return b.task();
}

// A landmark's name: its propositions, joined by " | " when it is disjunctive.
std::vector<std::string> names(const GroundTask& t, const LandmarkCountHeuristic& h,
                               const std::vector<std::uint32_t>& ids) {
  std::vector<std::string> out;
  for (std::uint32_t i : ids) {
    std::string name;
    for (FactId p : h.graph().landmarks[i].props) {
      if (!name.empty()) name += " | ";
      name += p < t.num_facts() ? t.fact_names[p]
                                : "(not " + t.fact_names[h.complemented_fact(p)] + ")";
    }
    out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> all_landmarks(const GroundTask& t, const LandmarkCountHeuristic& h) {
  std::vector<std::uint32_t> ids(h.graph().landmarks.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  return names(t, h, ids);
}

const search::Landmark& landmark(const GroundTask& t, const LandmarkCountHeuristic& h,
                                 const std::string& fact) {
  for (const auto& l : h.graph().landmarks)
    if (l.props.size() == 1 && l.prop < t.num_facts() && t.fact_names[l.prop] == fact) return l;
  throw std::runtime_error("no landmark " + fact);
}

TEST(Landmarks, DeliveryHasTheLoadedPackageAndTheTruckAtBothEnds) {
  const GroundTask t = delivery();
  const search::SearchTask st(t);
  const LandmarkCountHeuristic h(st, search::CostType::kOne);
  ASSERT_TRUE(h.graph().relaxed_solvable);
  EXPECT_EQ(all_landmarks(t, h),
            (std::vector<std::string>{"(at-p-A)", "(at-p-B)", "(at-t-A)", "(at-t-B)", "(in-p-t)"}));
  const auto& goal = landmark(t, h, "(at-p-B)");
  EXPECT_TRUE(goal.goal);
  EXPECT_EQ(names(t, h, goal.before),
            (std::vector<std::string>{"(at-p-A)", "(at-t-A)", "(at-t-B)", "(in-p-t)"}));
  // Unload is the only achiever: both its preconditions are true just before.
  EXPECT_EQ(names(t, h, goal.just_before), (std::vector<std::string>{"(at-t-B)", "(in-p-t)"}));
  EXPECT_TRUE(landmark(t, h, "(at-p-A)").initial);
  EXPECT_TRUE(landmark(t, h, "(at-p-A)").before.empty());
}

TEST(Landmarks, ACountOfWhatIsStillToBeReached) {
  const GroundTask t = delivery();
  const search::SearchTask st(t);
  LandmarkCountHeuristic h(st, search::CostType::kOne);
  std::vector<search::OpId> preferred;
  // Three landmarks not true at the start: loaded, truck at B, package at B.
  EXPECT_EQ(h.evaluate(st.initial_state().data(), &preferred), 3);
  // Load and drive-AB achieve landmarks due now; the idle truck's drive achieves none.
  std::sort(preferred.begin(), preferred.end());
  preferred.erase(std::unique(preferred.begin(), preferred.end()), preferred.end());
  std::vector<std::string> ops;
  for (auto o : preferred) ops.push_back(t.operators[o].name);
  EXPECT_EQ(ops, (std::vector<std::string>{"load", "drive-AB"}));
}

// What was reached is kept along the path: a landmark made true and false again stays
// reached, unless it is a goal or due just before a landmark still to come.
TEST(Landmarks, ReachedLandmarksAreKeptAlongThePathAndNeededAgainWhenDue) {
  const GroundTask t = delivery();
  const search::SearchTask st(t);
  LandmarkCountHeuristic h(st, search::CostType::kOne);
  search::StateRegistry reg(st.num_facts());
  auto op = [&](const std::string& name) {
    for (search::OpId i = 0; i < t.operators.size(); ++i)
      if (t.operators[i].name == name) return i;
    throw std::runtime_error(name);
  };
  const auto s0 = reg.insert(st.initial_state().data()).first;
  h.reached_initial(s0, reg.lookup(s0));
  std::vector<search::Word> buf(st.num_words());
  auto step = [&](search::StateId from, const std::string& name) {
    st.apply(reg.lookup(from), op(name), buf.data());
    const auto id = reg.insert(buf.data()).first;
    h.reached_by(from, op(name), id, reg.lookup(id));
    return id;
  };
  // Truck at B reached; but (at-t-A), reached at the start and false now, is needed again
  // just before loading, which is still to come: 2 unreached + 1 again.
  const auto s1 = step(s0, "drive-AB");
  EXPECT_EQ(h.evaluate_state(s1, reg.lookup(s1), nullptr), 3);
  // Back to A: at-t-A was reached at the start; at-t-B reached, not a goal, and unload (which
  // needs it just before) is still to come: needed again.
  const auto s2 = step(s1, "drive-BA");
  EXPECT_EQ(h.evaluate_state(s2, reg.lookup(s2), nullptr), 3);
  // The same state evaluated as if it were the start counts truck-at-B as never reached: 3.
  EXPECT_EQ(h.evaluate(reg.lookup(s2), nullptr), 3);
  // Load: in-p-t reached, (at-p-A) gone but no longer due; the truck at B still needed again.
  const auto s3 = step(s2, "load");
  EXPECT_EQ(h.evaluate_state(s3, reg.lookup(s3), nullptr), 2);
  // Drive: (at-t-A) false again, but nothing still to come needs it just before.
  const auto s4 = step(s3, "drive-AB");
  EXPECT_EQ(h.evaluate_state(s4, reg.lookup(s4), nullptr), 1);
  const auto s5 = step(s4, "unload");
  EXPECT_EQ(h.evaluate_state(s5, reg.lookup(s5), nullptr), 0);
}

// Landmarks over negative preconditions: lifting a needs (s-a-b) false, which only lifting b
// achieves. The complement proposition is a landmark ordered before (away-a).
TEST(Landmarks, AComplementPropositionIsALandmark) {
  TaskBuilder b;
  b.init({"s-a-b"}).goal({"away-a"});
  b.op("lift-a", {"!s-a-b"}, {"away-a"}, {});
  b.op("lift-b", {}, {"away-b"}, {"s-a-b"});
  const search::SearchTask st(b.task());
  LandmarkCountHeuristic h(st, search::CostType::kOne);
  EXPECT_EQ(all_landmarks(b.task(), h), (std::vector<std::string>{"(away-a)", "(not (s-a-b))"}));
  EXPECT_EQ(h.evaluate(st.initial_state().data(), nullptr), 2);
  const PlanResult r = plan(b.task(), [] {
    SearchOptions o;
    o.search = "lama";
    return o;
  }());
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plan.size(), 2u);
}

// A goal nothing achieves: h = ∞ at the start, and the search ends there; a goal deleted for
// good (true at the start, a landmark with no achiever once gone): ∞ after. Both generators.
TEST(Landmarks, RelaxedUnsolvableIsInfiniteAtTheStart) {
  for (const auto& [generator, config] :
       {std::pair{LandmarkGenerator::kZhuGivan, "lama:landmarks=zg"},
        std::pair{LandmarkGenerator::kRHW, "lama:landmarks=rhw"}}) {
    SCOPED_TRACE(config);
    TaskBuilder b;
    b.init({"s"}).goal({"never"});
    b.op("a", {"s"}, {"t"}, {});
    const search::SearchTask st(b.task());
    LandmarkCountHeuristic h(st, search::CostType::kOne, generator);
    EXPECT_FALSE(h.graph().relaxed_solvable);
    EXPECT_EQ(h.evaluate(st.initial_state().data(), nullptr), kInfinity);
    TaskBuilder c;
    c.init({"g", "s"}).goal({"g", "h"});
    c.op("spoil", {"s"}, {"h"}, {"g"});
    const search::SearchTask sc(c.task());
    LandmarkCountHeuristic hc(sc, search::CostType::kOne, generator);
    std::vector<search::Word> after(sc.num_words());
    sc.apply(sc.initial_state().data(), 0, after.data());
    hc.reached_initial(0, sc.initial_state().data());
    hc.reached_by(0, 0, 1, after.data());
    EXPECT_EQ(hc.evaluate_state(1, after.data(), nullptr), kInfinity);
    SearchOptions o;
    o.search = config;
    EXPECT_EQ(plan(c.task(), o).status, PlanStatus::kUnsolvable);
  }
}

// RHW back-chains from the goal over the achievers that can apply before it is first true: redo
// needs (flag), which only (done) itself gives, so it is not one of them. do-x and do-y share
// (have k), a landmark ordered greedy-necessarily before (done), and each needs the truck at
// one of x and y: a disjunctive landmark. Zhu-Givan counts redo among the achievers (it can
// apply in the relaxation), so it finds no greedy-necessary ordering, and no disjunction.
GroundTask two_ways() {
  TaskBuilder b;
  b.init({"at t s"}).goal({"done"});
  b.op("move-sx", {"at t s"}, {"at t x"}, {"at t s"});
  b.op("move-sy", {"at t s"}, {"at t y"}, {"at t s"});
  b.op("take-k", {"at t s"}, {"have k"}, {});
  b.op("do-x", {"at t x", "have k"}, {"done"}, {});
  b.op("do-y", {"at t y", "have k"}, {"done"}, {});
  b.op("mark", {"done"}, {"flag"}, {});
  b.op("redo", {"flag"}, {"done"}, {});
  return b.task();
}

TEST(Landmarks, RhwFindsADisjunctiveLandmarkAndGreedyNecessaryOrderingsZhuGivanMisses) {
  const GroundTask t = two_ways();
  const search::SearchTask st(t);
  const LandmarkCountHeuristic zg(st, search::CostType::kOne, LandmarkGenerator::kZhuGivan);
  const LandmarkCountHeuristic rhw(st, search::CostType::kOne, LandmarkGenerator::kRHW);
  EXPECT_EQ(all_landmarks(t, zg), (std::vector<std::string>{"(at t s)", "(done)", "(have k)"}));
  EXPECT_EQ(all_landmarks(t, rhw),
            (std::vector<std::string>{"(at t s)", "(at t x) | (at t y)", "(done)", "(have k)"}));
  EXPECT_TRUE(landmark(t, zg, "(done)").just_before.empty());
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(done)").just_before),
            (std::vector<std::string>{"(at t x) | (at t y)", "(have k)"}));
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(have k)").just_before),
            (std::vector<std::string>{"(at t s)"}));
  // Not yet reached at the start: (done) and (have k), and for RHW the truck at x or y.
  LandmarkCountHeuristic zg_h(st, search::CostType::kOne, LandmarkGenerator::kZhuGivan);
  LandmarkCountHeuristic rhw_h(st, search::CostType::kOne, LandmarkGenerator::kRHW);
  EXPECT_EQ(zg_h.evaluate(st.initial_state().data(), nullptr), 2);
  EXPECT_EQ(rhw_h.evaluate(st.initial_state().data(), nullptr), 3);
  // Take the key, then move: (have k) and the disjunction reached, (at t s) false but no longer
  // needed. Moving first is a dead end: (at t s), needed again just before
  // (have k), has no achiever.
  rhw_h.reached_initial(0, st.initial_state().data());
  std::vector<search::Word> s1(st.num_words()), s2(st.num_words());
  st.apply(st.initial_state().data(), 2, s1.data());  // take-k
  rhw_h.reached_by(0, 2, 1, s1.data());
  st.apply(s1.data(), 1, s2.data());  // move-sy
  rhw_h.reached_by(1, 1, 2, s2.data());
  EXPECT_EQ(rhw_h.evaluate_state(2, s2.data(), nullptr), 1);
  st.apply(st.initial_state().data(), 1, s1.data());  // move-sy first
  rhw_h.reached_by(0, 1, 3, s1.data());
  EXPECT_EQ(rhw_h.evaluate_state(3, s1.data(), nullptr), kInfinity);
}

// Whatever adds b deletes a: reaching goal a before goal b means making a true again later,
// so a is reasonably after b (Hoffmann et al.'s interference). Made true first, a does not
// count as reached until b is.
TEST(Landmarks, RhwOrdersAGoalReasonablyAfterOneWhoseAchieversDeleteIt) {
  TaskBuilder b;
  b.init({}).goal({"a", "b"});
  b.op("op-a", {}, {"a"}, {});
  b.op("op-b", {}, {"b"}, {"a"});
  const GroundTask& t = b.task();
  const search::SearchTask st(t);
  LandmarkCountHeuristic rhw(st, search::CostType::kOne, LandmarkGenerator::kRHW);
  LandmarkCountHeuristic zg(st, search::CostType::kOne, LandmarkGenerator::kZhuGivan);
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(a)").reasonable_before),
            (std::vector<std::string>{"(b)"}));
  EXPECT_TRUE(landmark(t, rhw, "(b)").reasonable_before.empty());
  search::StateRegistry reg(st.num_facts());
  const auto s0 = reg.insert(st.initial_state().data()).first;
  rhw.reached_initial(s0, reg.lookup(s0));
  zg.reached_initial(s0, reg.lookup(s0));
  std::vector<search::Word> buf(st.num_words());
  auto step = [&](search::StateId from, search::OpId op) {
    st.apply(reg.lookup(from), op, buf.data());
    const auto id = reg.insert(buf.data()).first;
    rhw.reached_by(from, op, id, reg.lookup(id));
    zg.reached_by(from, op, id, reg.lookup(id));
    return id;
  };
  const auto s1 = step(s0, 0);  // a first: it will be deleted by op-b
  EXPECT_EQ(zg.evaluate_state(s1, reg.lookup(s1), nullptr), 1);
  EXPECT_EQ(rhw.evaluate_state(s1, reg.lookup(s1), nullptr), 2);
  const auto s2 = step(s0, 1);  // b first
  EXPECT_EQ(rhw.evaluate_state(s2, reg.lookup(s2), nullptr), 1);
  const auto s3 = step(s2, 0);
  EXPECT_EQ(rhw.evaluate_state(s3, reg.lookup(s3), nullptr), 0);
  const PlanResult r = plan(t, [] {
    SearchOptions o;
    o.search = "lama:landmarks=rhw";
    return o;
  }());
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_TRUE(test::plan_solves(t, r.plan));
}

TEST(Landmarks, RhwAgreesWithZhuGivanOnDelivery) {
  const GroundTask t = delivery();
  const search::SearchTask st(t);
  const LandmarkCountHeuristic zg(st, search::CostType::kOne, LandmarkGenerator::kZhuGivan);
  const LandmarkCountHeuristic rhw(st, search::CostType::kOne, LandmarkGenerator::kRHW);
  ASSERT_TRUE(rhw.graph().relaxed_solvable);
  EXPECT_EQ(all_landmarks(t, rhw), all_landmarks(t, zg));
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(at-p-B)").just_before),
            (std::vector<std::string>{"(at-t-B)", "(in-p-t)"}));
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(in-p-t)").just_before),
            (std::vector<std::string>{"(at-p-A)", "(at-t-A)"}));
  // Driving back to A undoes B, so the truck at A is reasonably before the truck at B; it is
  // greedy-necessarily before it already, and the stronger ordering stays.
  EXPECT_EQ(names(t, rhw, landmark(t, rhw, "(at-t-B)").just_before),
            (std::vector<std::string>{"(at-t-A)"}));
  for (const auto& l : rhw.graph().landmarks) EXPECT_TRUE(l.reasonable_before.empty());
}

}  // namespace
}  // namespace pileplan::planner
