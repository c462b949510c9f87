// Zhu-Givan landmarks and the landmark-count heuristic on hand-made tasks whose landmarks and
// orderings are known, and the path dependence of what counts as reached.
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

std::vector<std::string> names(const GroundTask& t, const LandmarkCountHeuristic& h,
                               const std::vector<std::uint32_t>& ids) {
  std::vector<std::string> out;
  for (std::uint32_t i : ids) {
    const FactId p = h.graph().landmarks[i].prop;
    out.push_back(p < t.num_facts() ? t.fact_names[p]
                                    : "(not " + t.fact_names[h.complemented_fact(p)] + ")");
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
    if (l.prop < t.num_facts() && t.fact_names[l.prop] == fact) return l;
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

TEST(Landmarks, RelaxedUnsolvableIsInfiniteAtTheStart) {
  TaskBuilder b;
  b.init({"s"}).goal({"never"});
  b.op("a", {"s"}, {"t"}, {});
  const search::SearchTask st(b.task());
  LandmarkCountHeuristic h(st, search::CostType::kOne);
  EXPECT_FALSE(h.graph().relaxed_solvable);
  EXPECT_EQ(h.evaluate(st.initial_state().data(), nullptr), kInfinity);
  // A goal deleted for good: true at the start (so a landmark with no achiever), gone after.
  TaskBuilder c;
  c.init({"g", "s"}).goal({"g", "h"});
  c.op("spoil", {"s"}, {"h"}, {"g"});
  const search::SearchTask sc(c.task());
  LandmarkCountHeuristic hc(sc, search::CostType::kOne);
  std::vector<search::Word> after(sc.num_words());
  sc.apply(sc.initial_state().data(), 0, after.data());
  hc.reached_initial(0, sc.initial_state().data());
  hc.reached_by(0, 0, 1, after.data());
  EXPECT_EQ(hc.evaluate_state(1, after.data(), nullptr), kInfinity);
}

}  // namespace
}  // namespace pileplan::planner
