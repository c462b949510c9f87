// Validator tests: valid plans and their cost, each kind of failure with its step, plan-file
// syntax errors, and a cross-check against the instantiator on random walks.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "pddl_test_util.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/validate.h"

namespace pileplan::planner {
namespace {

struct Task {
  Domain d;
  Problem p;
};

Task load(const std::string& dir, const std::string& problem) {
  Task t{load_domain(test::ipc(dir + "/domain.pddl")), {}};
  t.p = load_problem(test::ipc(dir + "/" + problem), t.d);
  return t;
}

ValidationResult check(const Task& t, const std::string& plan) {
  return validate_plan(t.d, t.p, parse_plan(plan, "plan.txt"));
}

// probBLOCKS-4-0: all four blocks on the table; goal (on d c) (on c b) (on b a).
const char* kBlocksPlan = R"(; a comment line
(PICK-UP b)
(stack b a)
(pick-up c) (stack c b)
(pick-up d)
(stack d c)
; cost = 6 (unit cost)
)";

TEST(ValidatePlan, ParsesIpcPlanFormat) {
  const std::vector<PlanStep> plan = parse_plan(kBlocksPlan, "plan.txt");
  ASSERT_EQ(plan.size(), 6u);
  EXPECT_EQ(plan[0].action, "pick-up");
  EXPECT_EQ(plan[0].args, (std::vector<std::string>{"b"}));
  EXPECT_EQ(plan[0].line, 2);
  EXPECT_EQ(plan[3].line, 4);
  EXPECT_EQ(plan[3].column, 13);
}

TEST(ValidatePlan, PlanSyntaxErrors) {
  test::expect_error_at([] { parse_plan("(pick-up a)\n(stack a\n", "p.txt"); }, 2, 1,
                        "never closed");
  test::expect_error_at([] { parse_plan("(pick-up a))\n", "p.txt"); }, 1, 12, "without a matching");
  test::expect_error_at([] { parse_plan("(pick-up a)\n  stack a b\n", "p.txt"); }, 2, 3,
                        "expected a plan step");
  test::expect_error_at([] { parse_plan("(pick-up (a))\n", "p.txt"); }, 1, 10,
                        "nested parentheses");
  test::expect_error_at([] { parse_plan("\n ()\n", "p.txt"); }, 2, 2, "empty plan step");
  EXPECT_TRUE(parse_plan("; nothing\n", "p.txt").empty());
  // Plan files share the PDDL reader: names are ASCII, comments anything.
  test::expect_error_at(
      [] { parse_plan(std::string("(pick-up a)\n(stack a\0 b)\n", 25), "p.txt"); }, 2, 9,
      "invalid byte 0x00");
  test::expect_error_at([] { parse_plan("(pick-up \xe2\x82\xac)\n", "p.txt"); }, 1, 10,
                        "non-ASCII character U+20AC");
  EXPECT_EQ(parse_plan("(pick-up a) ; caf\xc3\xa9 \xff\n", "p.txt").size(), 1u);
}

TEST(ValidatePlan, ValidBlocksPlan) {
  const Task t = load("blocks", "probBLOCKS-4-0.pddl");
  const ValidationResult r = check(t, kBlocksPlan);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.failed_step, -1);
  EXPECT_EQ(r.cost, 6);
  EXPECT_TRUE(r.message.empty());
}

TEST(ValidatePlan, FailingPrecondition) {
  const Task t = load("blocks", "probBLOCKS-4-0.pddl");
  const ValidationResult r = check(t, "(pick-up b)\n(stack b a)\n(unstack a b)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 3);
  EXPECT_EQ(r.message, "step 3 (unstack a b): precondition (on a b) is false");
  EXPECT_EQ(r.cost, 2);
  // The hand is not empty after pick-up: the third conjunct fails.
  const ValidationResult r2 = check(t, "(pick-up b)\n(pick-up c)\n");
  EXPECT_EQ(r2.failed_step, 2);
  EXPECT_EQ(r2.message, "step 2 (pick-up c): precondition (handempty) is false");
}

TEST(ValidatePlan, UnknownActionWrongArityUnknownObject) {
  const Task t = load("blocks", "probBLOCKS-4-0.pddl");
  const ValidationResult a = check(t, "(pick-up b)\n(fly b)\n");
  EXPECT_EQ(a.failed_step, 2);
  EXPECT_EQ(a.message, "step 2 (fly b): unknown action 'fly'");
  const ValidationResult b = check(t, "(pick-up b a)\n");
  EXPECT_EQ(b.failed_step, 1);
  EXPECT_EQ(b.message, "step 1 (pick-up b a): action 'pick-up' takes 1 argument, got 2");
  const ValidationResult c = check(t, "(pick-up z)\n");
  EXPECT_EQ(c.failed_step, 1);
  EXPECT_EQ(c.message, "step 1 (pick-up z): unknown object 'z'");
}

TEST(ValidatePlan, GoalNotReached) {
  const Task t = load("blocks", "probBLOCKS-4-0.pddl");
  const ValidationResult r = check(t, "(pick-up b)\n(stack b a)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, -1);
  EXPECT_EQ(r.message, "goal (on d c) is false after the last step");
  EXPECT_EQ(r.cost, 2);
}

TEST(ValidatePlan, WrongType) {
  const Task t = load("elevators-sat08-strips", "p01.pddl");
  const ValidationResult r = check(t, "(move-up-slow fast0 n4 n5)\n");
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.message,
            "step 1 (move-up-slow fast0 n4 n5): object 'fast0' is not of type 'slow-elevator' "
            "(parameter ?lift)");
}

// Elevators p01 by hand: travel costs 6+6, 25+7, 8+8, 6, 7+6 from p01's :init.
const char* kElevatorsPlan = R"(
(move-down-slow slow0-0 n4 n3)
(board p0 slow0-0 n3 n0 n1)
(move-up-slow slow0-0 n3 n4)
(leave p0 slow0-0 n4 n1 n0)
(move-down-fast fast0 n8 n0)
(board p3 fast0 n0 n0 n1)
(move-up-fast fast0 n0 n2)
(leave p3 fast0 n2 n1 n0)
(move-down-slow slow0-0 n4 n1)
(board p1 slow0-0 n1 n0 n1)
(move-up-slow slow0-0 n1 n4)
(leave p1 slow0-0 n4 n1 n0)
(board p1 slow1-0 n4 n0 n1)
(move-up-slow slow1-0 n4 n5)
(leave p1 slow1-0 n5 n1 n0)
(move-up-slow slow1-0 n5 n7)
(board p2 slow1-0 n7 n0 n1)
(move-down-slow slow1-0 n7 n6)
(leave p2 slow1-0 n6 n1 n0)
)";

TEST(ValidatePlan, ElevatorsCosts) {
  const Task t = load("elevators-sat08-strips", "p01.pddl");
  const ValidationResult r = check(t, kElevatorsPlan);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.cost, 79);
  // Without its last step the goal (passenger-at p2 n6) is missing.
  std::string prefix = kElevatorsPlan;
  prefix = prefix.substr(0, prefix.rfind("(leave"));
  const ValidationResult r2 = check(t, prefix);
  EXPECT_FALSE(r2.valid);
  EXPECT_EQ(r2.message, "goal (passenger-at p2 n6) is false after the last step");
  EXPECT_EQ(r2.cost, 79);  // leave costs nothing
}

TEST(ValidatePlan, ConditionalEffectsMiconicAdl) {
  const Task t = load("miconic-simpleadl", "s1-0.pddl");
  const ValidationResult r = check(t, "(up f0 f1)\n(stop f1)\n(down f1 f0)\n(stop f0)\n");
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.cost, 4);
  // Stopping at f0 before boarding at f1 serves nobody.
  const ValidationResult r2 = check(t, "(stop f0)\n(up f0 f1)\n(down f1 f0)\n(stop f0)\n");
  EXPECT_FALSE(r2.valid);
  EXPECT_EQ(r2.message, "goal (served p0) is false after the last step");
}

TEST(ValidatePlan, QuantifiedPreconditionExplained) {
  const Domain d = parse_domain(R"((define (domain q) (:requirements :adl)
    (:predicates (done ?x) (finished))
    (:action finish :precondition (forall (?x) (done ?x)) :effect (finished))
    (:action do :parameters (?x) :effect (done ?x))))",
                                "q.pddl");
  const Problem p =
      parse_problem("(define (problem q1) (:domain q) (:objects a b c) (:init) (:goal (finished)))",
                    "q1.pddl", d);
  const ValidationResult bad = validate_plan(d, p, parse_plan("(do a)\n(do c)\n(finish)\n", "p"));
  EXPECT_EQ(bad.failed_step, 3);
  EXPECT_EQ(bad.message, "step 3 (finish): precondition (done b) is false");
  const ValidationResult good =
      validate_plan(d, p, parse_plan("(do a)\n(do b)\n(do c)\n(finish)\n", "p"));
  EXPECT_TRUE(good.valid) << good.message;
}

TEST(ValidatePlan, DisjunctivePreconditionAndGoal) {
  const Domain d = parse_domain(R"((define (domain adl) (:requirements :adl :typing)
    (:types room)
    (:predicates (robot ?r - room) (door ?a ?b - room) (lit ?r - room) (dark ?r - room))
    (:action go :parameters (?from ?to - room)
      :precondition (and (robot ?from) (or (door ?from ?to) (door ?to ?from)))
      :effect (and (not (robot ?from)) (robot ?to)))
    (:action light :parameters (?r - room)
      :precondition (and (robot ?r) (imply (dark ?r) (exists (?o - room) (lit ?o))))
      :effect (lit ?r))))",
                                "adl.pddl");
  const Problem p = parse_problem(R"((define (problem p) (:domain adl)
    (:objects r1 r2 r3 - room)
    (:init (robot r1) (door r2 r1) (door r2 r3) (dark r3))
    (:goal (or (lit r3) (and (lit r1) (lit r2) (lit r3))))))",
                                  "p.pddl", d);
  // go r1 r2 uses the reversed door; light r3 needs some lit room because r3 is dark.
  const ValidationResult ok =
      validate_plan(d, p, parse_plan("(go r1 r2)\n(light r2)\n(go r2 r3)\n(light r3)\n", "plan"));
  EXPECT_TRUE(ok.valid) << ok.message;
  EXPECT_EQ(ok.cost, 4);
  const ValidationResult dark =
      validate_plan(d, p, parse_plan("(go r1 r2)\n(go r2 r3)\n(light r3)\n", "plan"));
  EXPECT_EQ(dark.failed_step, 3);
  EXPECT_EQ(dark.message,
            "step 3 (light r3): precondition (imply (dark r3) (exists (?o) (lit ?o))) is false");
  const ValidationResult nodoor = validate_plan(d, p, parse_plan("(go r1 r3)\n", "plan"));
  EXPECT_EQ(nodoor.failed_step, 1);
  EXPECT_EQ(nodoor.message,
            "step 1 (go r1 r3): precondition (or (door r1 r3) (door r3 r1)) is false");
  const ValidationResult short_plan =
      validate_plan(d, p, parse_plan("(go r1 r2)\n(light r2)\n", "plan"));
  EXPECT_EQ(short_plan.message,
            "goal (or (lit r3) (and (lit r1) (lit r2) (lit r3))) is false after the last step");
}

// Random walks in the ground task must be executable under the lifted semantics, with the
// same cost: the two implementations check each other.
TEST(ValidatePlan, AgreesWithInstantiatorOnRandomWalks) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"blocks", "probBLOCKS-6-0.pddl"},
      {"miconic-simpleadl", "s5-0.pddl"},
      {"elevators-sat08-strips", "p03.pddl"},
      {"mprime", "prob01.pddl"},
      {"depot", "p01.pddl"},
      {"satellite", "p01-pfile1.pddl"}};
  std::mt19937 rng(42);
  for (const auto& [dir, prob] : cases) {
    SCOPED_TRACE(dir + "/" + prob);
    const Task t = load(dir, prob);
    const GroundTask g = instantiate(t.d, t.p);
    std::vector<bool> state(g.num_facts(), false);
    for (FactId f : g.initial) state[f] = true;
    auto holds = [&](const std::vector<Literal>& ls) {
      for (const Literal& l : ls)
        if (state[l.fact] != l.value) return false;
      return true;
    };
    std::string plan;
    std::int64_t cost = 0;
    int steps = 0;
    for (; steps < 40; ++steps) {
      std::vector<const Operator*> app;
      for (const Operator& o : g.operators)
        if (!o.auxiliary && holds(o.precondition)) app.push_back(&o);
      if (app.empty()) break;
      const Operator* o = app[rng() % app.size()];
      std::vector<Literal> fired;
      for (const Effect& e : o->effects)
        if (holds(e.conditions)) fired.push_back(e.literal);
      for (const Literal& l : fired)
        if (!l.value) state[l.fact] = false;
      for (const Literal& l : fired)
        if (l.value) state[l.fact] = true;
      plan += o->ipc_string() + "\n";
      cost += o->cost;
    }
    ASSERT_GT(steps, 0);
    const ValidationResult r = check(t, plan);
    EXPECT_EQ(r.failed_step, -1) << r.message;
    EXPECT_EQ(r.cost, cost);
    EXPECT_EQ(r.valid, holds(g.goal));
  }
}

}  // namespace
}  // namespace pileplan::planner
