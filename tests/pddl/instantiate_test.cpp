// Instantiation tests: hand-counted operators on small IPC problems, static predicates gone,
// conditional effects kept, disjunctions and quantifiers compiled, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <type_traits>

#include "pddl_test_util.h"
#include "pileplan/planner/instantiate.h"

namespace pileplan::planner {
namespace {

GroundTask ground(const std::string& dir, const std::string& problem,
                  InstantiateStats* stats = nullptr) {
  const Domain d = load_domain(test::ipc(dir + "/domain.pddl"));
  const Problem p = load_problem(test::ipc(dir + "/" + problem), d);
  return instantiate(d, p, stats);
}

GroundTask ground_text(const std::string& domain, const std::string& problem) {
  const Domain d = parse_domain(domain, "d.pddl");
  const Problem p = parse_problem(problem, "p.pddl", d);
  return instantiate(d, p);
}

std::size_t count_ops(const GroundTask& t, const std::string& name) {
  return std::count_if(t.operators.begin(), t.operators.end(),
                       [&](const Operator& o) { return o.name == name; });
}

const Operator* find_op(const GroundTask& t, const std::string& ipc) {
  for (const Operator& o : t.operators)
    if (o.ipc_string() == ipc) return &o;
  return nullptr;
}

std::string lit(const GroundTask& t, const Literal& l) {
  return (l.value ? "" : "not ") + t.fact_names[l.fact];
}

std::set<std::string> lits(const GroundTask& t, const std::vector<Literal>& ls) {
  std::set<std::string> out;
  for (const Literal& l : ls) out.insert(lit(t, l));
  return out;
}

bool has_fact_with_prefix(const GroundTask& t, const std::string& prefix) {
  return std::any_of(t.fact_names.begin(), t.fact_names.end(),
                     [&](const std::string& f) { return f.rfind(prefix, 0) == 0; });
}

TEST(Instantiate, BlocksHandCount) {
  // 4 blocks: pick-up 4, put-down 4, stack and unstack 4x4 each (the domain does not forbid
  // ?x = ?y, and (on a a) is relaxed-reachable through (stack a a)).
  InstantiateStats st;
  const GroundTask t = ground("blocks", "probBLOCKS-4-0.pddl", &st);
  EXPECT_EQ(count_ops(t, "pick-up"), 4u);
  EXPECT_EQ(count_ops(t, "put-down"), 4u);
  EXPECT_EQ(count_ops(t, "stack"), 16u);
  EXPECT_EQ(count_ops(t, "unstack"), 16u);
  EXPECT_EQ(t.operators.size(), 40u);
  // on 16, ontable 4, clear 4, holding 4, handempty 1.
  EXPECT_EQ(t.num_facts(), 29u);
  EXPECT_EQ(st.operators, 40u);
  EXPECT_EQ(st.facts, 29u);
  EXPECT_EQ(t.initial.size(), 9u);
  EXPECT_EQ(lits(t, t.goal), (std::set<std::string>{"(on d c)", "(on c b)", "(on b a)"}));
  const Operator* op = find_op(t, "(unstack a b)");
  ASSERT_NE(op, nullptr);
  EXPECT_EQ(lits(t, op->precondition),
            (std::set<std::string>{"(on a b)", "(clear a)", "(handempty)"}));
  EXPECT_EQ(op->cost, 1);
  EXPECT_FALSE(t.uses_action_costs);
  for (const Operator& o : t.operators) EXPECT_FALSE(o.auxiliary);
}

TEST(Instantiate, GripperStaticPredicatesAreGone) {
  // prob01: 2 rooms, 4 balls, 2 grippers: move 2x2, pick and drop 4x2x2 each.
  InstantiateStats st;
  const GroundTask t = ground("gripper", "prob01.pddl", &st);
  EXPECT_EQ(count_ops(t, "move"), 4u);
  EXPECT_EQ(count_ops(t, "pick"), 16u);
  EXPECT_EQ(count_ops(t, "drop"), 16u);
  EXPECT_EQ(st.static_predicates, 3u);
  for (const char* p : {"(room", "(ball", "(gripper"}) EXPECT_FALSE(has_fact_with_prefix(t, p));
  const Operator* op = find_op(t, "(pick ball1 rooma left)");
  ASSERT_NE(op, nullptr);
  EXPECT_EQ(lits(t, op->precondition),
            (std::set<std::string>{"(at ball1 rooma)", "(at-robby rooma)", "(free left)"}));
  // No operator picks a room up: its static (ball ?obj) is false.
  EXPECT_EQ(find_op(t, "(pick rooma rooma left)"), nullptr);
}

TEST(Instantiate, MiconicAdlKeepsConditionalEffects) {
  // s1-0: passenger p0 from f1 to f0, lift at f0, (above f0 f1).
  const GroundTask t = ground("miconic-simpleadl", "s1-0.pddl");
  ASSERT_EQ(t.operators.size(), 4u);  // stop f0, stop f1, up f0 f1, down f1 f0
  const Operator* stop0 = find_op(t, "(stop f0)");
  const Operator* stop1 = find_op(t, "(stop f1)");
  ASSERT_NE(stop0, nullptr);
  ASSERT_NE(stop1, nullptr);
  ASSERT_NE(find_op(t, "(up f0 f1)"), nullptr);
  ASSERT_NE(find_op(t, "(down f1 f0)"), nullptr);
  EXPECT_EQ(find_op(t, "(up f1 f0)"), nullptr);  // (above f1 f0) is statically false
  // At f0 (p0's destination) the lift lets boarded passengers out, conditionally.
  ASSERT_EQ(stop0->effects.size(), 2u);
  for (const Effect& e : stop0->effects)
    EXPECT_EQ(lits(t, e.conditions), (std::set<std::string>{"(boarded p0)"}));
  std::set<std::string> outcomes;
  for (const Effect& e : stop0->effects) outcomes.insert(lit(t, e.literal));
  EXPECT_EQ(outcomes, (std::set<std::string>{"not (boarded p0)", "(served p0)"}));
  // At f1 (p0's origin) it boards p0 if not served; the static (origin p0 f1) is gone.
  ASSERT_EQ(stop1->effects.size(), 1u);
  EXPECT_EQ(lit(t, stop1->effects[0].literal), "(boarded p0)");
  EXPECT_EQ(lits(t, stop1->effects[0].conditions), (std::set<std::string>{"not (served p0)"}));
  EXPECT_FALSE(has_fact_with_prefix(t, "(origin"));
  EXPECT_FALSE(has_fact_with_prefix(t, "(destin"));
  EXPECT_FALSE(has_fact_with_prefix(t, "(above"));
}

TEST(Instantiate, MprimeEqualityEvaluated) {
  const GroundTask t = ground("mprime", "prob01.pddl");
  ASSERT_GT(count_ops(t, "drink"), 0u);
  for (const Operator& o : t.operators) {
    if (o.name == "drink") {
      EXPECT_NE(o.args[0], o.args[1]) << o.ipc_string();
    }
  }
}

TEST(Instantiate, ElevatorsActionCosts) {
  const Domain d = load_domain(test::ipc("elevators-sat08-strips/domain.pddl"));
  const Problem p = load_problem(test::ipc("elevators-sat08-strips/p01.pddl"), d);
  const GroundTask t = instantiate(d, p);
  EXPECT_TRUE(t.uses_action_costs);
  // (travel-slow n3 n4) = 6, (travel-fast n0 n8) = 25 in p01's :init.
  const Operator* down = find_op(t, "(move-down-slow slow0-0 n4 n3)");
  ASSERT_NE(down, nullptr);
  EXPECT_EQ(down->cost, 6);
  const Operator* fast = find_op(t, "(move-down-fast fast0 n8 n0)");
  ASSERT_NE(fast, nullptr);
  EXPECT_EQ(fast->cost, 25);
  // Boarding has no cost effect: 0 under the metric.
  const Operator* board = find_op(t, "(board p0 slow0-0 n3 n0 n1)");
  ASSERT_NE(board, nullptr);
  EXPECT_EQ(board->cost, 0);
  // Every move's cost is the fluent of its two floors.
  const int slow = d.find_function("travel-slow");
  for (const Operator& o : t.operators) {
    if (o.name != "move-up-slow") continue;
    const auto key = std::make_pair(
        slow, std::vector<ObjectId>{p.find_object(o.args[1]), p.find_object(o.args[2])});
    EXPECT_EQ(o.cost, p.function_values.at(key)) << o.ipc_string();
  }
}

// An independent, naive relaxed exploration for STRIPS domains (preconditions are conjunctions
// of positive atoms): every type-correct binding is tried in rounds until nothing new is
// reached. The instantiator must find exactly the same bindings.
std::set<std::string> naive_reachable_bindings(const Domain& d, const Problem& p) {
  std::set<std::vector<int>> reached;
  for (const GroundAtom& g : p.init) {
    std::vector<int> k{g.predicate};
    k.insert(k.end(), g.args.begin(), g.args.end());
    reached.insert(k);
  }
  auto ground = [](const Atom& a, const std::vector<ObjectId>& b) {
    std::vector<int> k{a.predicate};
    for (const Term& t : a.args) k.push_back(t.kind == Term::Kind::Variable ? b[t.index] : t.index);
    return k;
  };
  std::set<std::string> found;
  for (bool changed = true; changed;) {
    changed = false;
    for (const Action& a : d.actions) {
      std::vector<const Atom*> pre;
      if (a.precondition.kind == Condition::Kind::Atom) pre.push_back(&a.precondition.atom);
      for (const Condition& c : a.precondition.children) {
        EXPECT_EQ(c.kind, Condition::Kind::Atom) << "not a STRIPS domain";
        pre.push_back(&c.atom);
      }
      std::vector<ObjectId> b(a.variables.size(), 0);
      std::function<void(int)> rec = [&](int k) {
        if (k == a.num_parameters) {
          for (const Atom* at : pre)
            if (!reached.count(ground(*at, b))) return;
          std::string name = "(" + a.name;
          for (int i = 0; i < a.num_parameters; ++i) name += " " + p.objects[b[i]].name;
          if (!found.insert(name + ")").second) return;
          for (const LiftedEffect& e : a.effects)
            if (e.add && reached.insert(ground(e.atom, b)).second) changed = true;
          changed = true;
          return;
        }
        for (ObjectId o = 0; o < static_cast<ObjectId>(p.objects.size()); ++o) {
          if (!d.is_subtype(p.objects[o].type, a.variables[k].type)) continue;
          b[k] = o;
          rec(k + 1);
        }
      };
      rec(0);
    }
  }
  return found;
}

TEST(Instantiate, MatchesNaiveExplorationOnStripsDomains) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"blocks", "probBLOCKS-5-0.pddl"},
      {"gripper", "prob02.pddl"},
      {"logistics00", "probLOGISTICS-4-0.pddl"},
      {"miconic", "s3-0.pddl"},
      {"depot", "p01.pddl"},
      {"satellite", "p02-pfile2.pddl"},
      {"elevators-sat08-strips", "p01.pddl"},
      {"visitall-sat11-strips", "problem12.pddl"}};
  for (const auto& [dir, prob] : cases) {
    SCOPED_TRACE(dir + "/" + prob);
    const Domain d = load_domain(test::ipc(dir + "/domain.pddl"));
    const Problem p = load_problem(test::ipc(dir + "/" + prob), d);
    const GroundTask t = instantiate(d, p);
    std::set<std::string> ours;
    for (const Operator& o : t.operators) ours.insert(o.ipc_string());
    EXPECT_EQ(ours.size(), t.operators.size());
    const std::set<std::string> naive = naive_reachable_bindings(d, p);
    EXPECT_EQ(ours, naive);
  }
}

TEST(Instantiate, AllIpcDomainsInstantiateDeterministically) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"blocks", "probBLOCKS-9-0.pddl"},          {"depot", "p01.pddl"},
      {"elevators-sat08-strips", "p05.pddl"},     {"gripper", "prob05.pddl"},
      {"logistics00", "probLOGISTICS-10-0.pddl"}, {"miconic", "s10-0.pddl"},
      {"miconic-simpleadl", "s10-0.pddl"},        {"mprime", "prob05.pddl"},
      {"satellite", "p05-pfile5.pddl"},           {"visitall-sat11-strips", "problem12.pddl"}};
  for (const auto& [dir, prob] : cases) {
    SCOPED_TRACE(dir + "/" + prob);
    const GroundTask a = ground(dir, prob);
    const GroundTask b = ground(dir, prob);
    EXPECT_FALSE(a.operators.empty());
    EXPECT_FALSE(a.goal.empty());
    EXPECT_EQ(a.fact_names, b.fact_names);
    EXPECT_EQ(a.initial, b.initial);
    ASSERT_EQ(a.operators.size(), b.operators.size());
    for (std::size_t i = 0; i < a.operators.size(); ++i) {
      EXPECT_EQ(a.operators[i].ipc_string(), b.operators[i].ipc_string());
      EXPECT_EQ(a.operators[i].precondition, b.operators[i].precondition);
      EXPECT_EQ(a.operators[i].cost, b.operators[i].cost);
    }
    // No operator twice (a split action differs in its precondition).
    std::set<std::string> distinct;
    for (const Operator& o : a.operators) {
      std::string key = o.ipc_string();
      for (const Literal& l : o.precondition) key += " " + lit(a, l);
      distinct.insert(key);
    }
    EXPECT_EQ(distinct.size(), a.operators.size());
    // Facts are distinct and ids in range.
    EXPECT_EQ(std::set<std::string>(a.fact_names.begin(), a.fact_names.end()).size(),
              a.num_facts());
    for (const Operator& o : a.operators) {
      for (const Literal& l : o.precondition) EXPECT_LT(l.fact, a.num_facts());
      for (const Effect& e : o.effects) EXPECT_LT(e.literal.fact, a.num_facts());
    }
  }
}

// --- compilation of ADL constructs on small hand-written tasks --------------------------------

const char* kAdl = R"((define (domain adl)
  (:requirements :adl :typing)
  (:types room ball)
  (:predicates (at ?b - ball ?r - room) (robot ?r - room) (door ?a ?b - room) (lit ?r - room)
               (locked) (painted ?b - ball) (magic))
  (:action go :parameters (?from ?to - room)
    :precondition (and (robot ?from) (or (door ?from ?to) (door ?to ?from)))
    :effect (and (not (robot ?from)) (robot ?to)))
  (:action light :parameters (?r - room)
    :precondition (and (robot ?r) (not (locked)) (exists (?b - ball) (at ?b ?r)))
    :effect (lit ?r))
  (:action paint-all :parameters (?r - room)
    :precondition (and (robot ?r) (forall (?b - ball) (imply (at ?b ?r) (not (painted ?b)))))
    :effect (forall (?b - ball) (when (at ?b ?r) (painted ?b))))
  (:action conjure :parameters () :precondition (magic) :effect (locked)))
)";

const char* kAdlProblem = R"((define (problem p) (:domain adl)
  (:objects r1 r2 r3 - room b1 b2 - ball)
  (:init (robot r1) (door r1 r2) (door r3 r2) (at b1 r2) (at b2 r2))
  (:goal (or (lit r2) (and (painted b1) (painted b2)))))
)";

TEST(Instantiate, DisjunctivePreconditionSplitsOperators) {
  const GroundTask t = ground_text(kAdl, kAdlProblem);
  // go r1 r2 (door r1 r2), go r2 r1 (door r1 r2 reversed), go r2 r3, go r3 r2; one disjunct
  // each because the other door is statically false.
  EXPECT_EQ(count_ops(t, "go"), 4u);
  EXPECT_NE(find_op(t, "(go r2 r3)"), nullptr);
  EXPECT_EQ(find_op(t, "(go r1 r3)"), nullptr);
  EXPECT_FALSE(has_fact_with_prefix(t, "(door"));
  EXPECT_FALSE(has_fact_with_prefix(t, "(at "));  // (at ...) is static too
}

TEST(Instantiate, ExistsAndForallExpanded) {
  const GroundTask t = ground_text(kAdl, kAdlProblem);
  // light: only in r2 are there balls; (not (locked)) stays only if locked is reachable, and
  // conjure needs the unreachable (magic), so it is not instantiated and locked never holds.
  EXPECT_EQ(count_ops(t, "light"), 1u);
  EXPECT_EQ(count_ops(t, "conjure"), 0u);
  const Operator* light = find_op(t, "(light r2)");
  ASSERT_NE(light, nullptr);
  EXPECT_EQ(lits(t, light->precondition), (std::set<std::string>{"(robot r2)"}));
  // paint-all r2: both balls are in r2, so the forall needs both unpainted, and the
  // conditional effects are implied by static facts: unconditional.
  const Operator* paint = find_op(t, "(paint-all r2)");
  ASSERT_NE(paint, nullptr);
  EXPECT_EQ(lits(t, paint->precondition),
            (std::set<std::string>{"(robot r2)", "not (painted b1)", "not (painted b2)"}));
  ASSERT_EQ(paint->effects.size(), 2u);
  for (const Effect& e : paint->effects) EXPECT_TRUE(e.conditions.empty());
  // In r1 and r3 no ball is present: paint-all applies with no effect beyond nothing.
  const Operator* paint1 = find_op(t, "(paint-all r1)");
  ASSERT_NE(paint1, nullptr);
  EXPECT_TRUE(paint1->effects.empty());
}

TEST(Instantiate, DisjunctiveGoalUsesAuxiliaryOperators) {
  const GroundTask t = ground_text(kAdl, kAdlProblem);
  ASSERT_EQ(t.goal.size(), 1u);
  EXPECT_EQ(t.fact_names[t.goal[0].fact], "(@goal-reached)");
  std::vector<const Operator*> aux;
  for (const Operator& o : t.operators)
    if (o.auxiliary) aux.push_back(&o);
  ASSERT_EQ(aux.size(), 2u);
  std::set<std::set<std::string>> pres;
  for (const Operator* o : aux) {
    EXPECT_EQ(o->cost, 0);
    ASSERT_EQ(o->effects.size(), 1u);
    EXPECT_EQ(o->effects[0].literal, t.goal[0]);
    pres.insert(lits(t, o->precondition));
  }
  EXPECT_EQ(pres,
            (std::set<std::set<std::string>>{{"(lit r2)"}, {"(painted b1)", "(painted b2)"}}));
}

TEST(Instantiate, NegativeConditionsIgnoredForReachability) {
  // b needs (not (q)) and (q) is initially true: b is still instantiated (relaxed).
  const GroundTask t = ground_text(
      "(define (domain n) (:requirements :negative-preconditions) (:predicates (p) (q) (r))"
      " (:action a :precondition (p) :effect (not (q)))"
      " (:action b :precondition (and (not (q)) (p)) :effect (r)))",
      "(define (problem n1) (:domain n) (:init (p) (q)) (:goal (r)))");
  ASSERT_EQ(t.operators.size(), 2u);
  const Operator* b = find_op(t, "(b)");
  ASSERT_NE(b, nullptr);
  // (p) is static (no action changes it) and true: evaluated away.
  EXPECT_EQ(lits(t, b->precondition), (std::set<std::string>{"not (q)"}));
}

TEST(Instantiate, BindingMatchingOneFactTwiceIsBuiltOnce) {
  // (pair x x) matches (p x) with both atoms: still one operator per binding, 2x2 in all.
  const GroundTask t = ground_text(
      "(define (domain two) (:predicates (p ?x) (q ?x ?y))"
      " (:action pair :parameters (?x ?y) :precondition (and (p ?x) (p ?y)) :effect (q ?x ?y)))",
      "(define (problem two1) (:domain two) (:objects a b) (:init (p a) (p b)) (:goal (q a b)))");
  EXPECT_EQ(count_ops(t, "pair"), 4u);
  EXPECT_NE(find_op(t, "(pair a a)"), nullptr);
  EXPECT_NE(find_op(t, "(pair b a)"), nullptr);
}

TEST(Instantiate, RedundantDeletesAreDropped) {
  // In a: (not (p)) is overridden by the unconditional (p); (not (q)) deletes what the
  // precondition requires false (b makes q reachable); (not (r)) under a condition stays, as
  // does the conditional add of (s).
  const GroundTask t = ground_text(
      "(define (domain e) (:requirements :adl) (:predicates (p) (q) (r) (s) (go))"
      " (:action a :precondition (and (go) (not (q)))"
      "  :effect (and (not (p)) (p) (not (q)) (when (p) (not (r))) (when (r) (s))))"
      " (:action b :precondition (go) :effect (q)))",
      "(define (problem e1) (:domain e) (:init (go) (r)) (:goal (s)))");
  const Operator* a = find_op(t, "(a)");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(lits(t, a->precondition), (std::set<std::string>{"not (q)"}));
  std::set<std::string> effects;
  for (const Effect& e : a->effects) {
    std::string c;
    for (const Literal& l : e.conditions) c += lit(t, l) + " ";
    effects.insert(c + "=> " + lit(t, e.literal));
  }
  EXPECT_EQ(effects, (std::set<std::string>{"=> (p)", "(p) => not (r)", "(r) => (s)"}));
}

TEST(Instantiate, UnsatisfiableStaticGoalStaysUnsolvable) {
  // The goal names a static atom that is false: the task must not silently lose it.
  const GroundTask t = ground_text(
      "(define (domain s) (:predicates (p ?x) (s ?x)) (:constants a b)"
      " (:action go :parameters (?x) :precondition (s ?x) :effect (p ?x)))",
      "(define (problem s1) (:domain s) (:init (s a)) (:goal (and (p a) (s b))))");
  ASSERT_EQ(t.goal.size(), 2u);
  const auto goal = lits(t, t.goal);
  EXPECT_TRUE(goal.count("(s b)"));
  for (const Operator& o : t.operators)
    for (const Effect& e : o.effects) EXPECT_NE(t.fact_names[e.literal.fact], "(s b)");
  for (FactId f : t.initial) EXPECT_NE(t.fact_names[f], "(s b)");
}

TEST(Instantiate, TooDisjunctivePreconditionIsAnError) {
  // forall over 13 objects of a two-way or: 2^13 disjuncts, above the limit of 4096.
  const Domain d = parse_domain(R"((define (domain big) (:requirements :adl)
    (:predicates (p ?x) (q ?x) (done))
    (:action finish :precondition (forall (?x) (or (p ?x) (q ?x))) :effect (done))
    (:action mark :parameters (?x) :effect (and (p ?x) (q ?x)))))",
                                "big.pddl");
  std::string objects;
  for (int i = 0; i < 13; ++i) objects += " o" + std::to_string(i);
  const Problem p = parse_problem(
      "(define (problem b1) (:domain big) (:objects" + objects + ") (:init) (:goal (done)))",
      "b1.pddl", d);
  try {
    instantiate(d, p);
    FAIL() << "expected the disjunct limit";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "big.pddl");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(e.message().find("precondition of action 'finish' has more than 4096"),
              std::string::npos)
        << e.what();
  }
}

TEST(Instantiate, MissingCostValueIsAnError) {
  const Domain d = parse_domain(R"((define (domain c) (:requirements :action-costs)
    (:predicates (at ?x)) (:functions (total-cost) - number (len ?a ?b) - number)
    (:action go :parameters (?a ?b) :precondition (at ?a)
      :effect (and (at ?b) (increase (total-cost) (len ?a ?b))))))",
                                "c.pddl");
  const Problem p = parse_problem(
      "(define (problem c1) (:domain c) (:objects x y) (:init (at x) (= (len x y) 2))"
      " (:goal (at y)) (:metric minimize (total-cost)))",
      "c1.pddl", d);
  try {
    instantiate(d, p);
    FAIL() << "expected an error for the undefined (len x x)";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("(len x x)"), std::string::npos) << e.what();
    // At the problem's :init, where the value is missing, naming where the action asks for it.
    EXPECT_EQ(e.where().file, "c1.pddl");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.where().column, 49);
    EXPECT_NE(e.message().find("action 'go' (c.pddl:4:51)"), std::string::npos) << e.what();
  }
  // Without an :init section the problem's define is the place.
  const Domain d2 = parse_domain(R"((define (domain c) (:requirements :action-costs)
    (:predicates (at ?x)) (:functions (total-cost) - number (len ?a ?b) - number)
    (:action go :parameters (?a ?b) :effect (and (at ?b) (increase (total-cost) (len ?a ?b))))))",
                                 "c.pddl");
  const Problem p2 = parse_problem(
      "\n (define (problem c2) (:domain c) (:objects x)\n (:goal (at x)) (:metric minimize "
      "(total-cost)))",
      "c2.pddl", d2);
  try {
    instantiate(d2, p2);
    FAIL() << "expected an error for the undefined (len x x)";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 2) << e.what();
    EXPECT_EQ(e.where().column, 2) << e.what();
  }
}

// Every problem of the ten IPC domains (the whole collection) parses; the five smallest files of
// each instantiate to a task whose goal is not trivially reached.
TEST(Instantiate, EveryIpcProblemParses) {
  namespace fs = std::filesystem;
  std::size_t problems = 0;
  for (const char* dir :
       {"blocks", "depot", "elevators-sat08-strips", "gripper", "logistics00", "miconic",
        "miconic-simpleadl", "mprime", "satellite", "visitall-sat11-strips"}) {
    SCOPED_TRACE(dir);
    const Domain d = load_domain(test::ipc_collection_path(std::string(dir) + "/domain.pddl"));
    std::vector<std::pair<std::uintmax_t, std::string>> files;
    for (const auto& e : fs::directory_iterator(test::ipc_collection_path(dir)))
      if (e.path().filename() != "domain.pddl" && e.path().extension() == ".pddl")
        files.emplace_back(e.file_size(), e.path().string());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 5u);
    for (std::size_t i = 0; i < files.size(); ++i) {
      SCOPED_TRACE(files[i].second);
      const Problem p = load_problem(files[i].second, d);
      ++problems;
      if (i >= 5) continue;
      const GroundTask t = instantiate(d, p);
      EXPECT_FALSE(t.operators.empty());
      std::vector<bool> init(t.num_facts(), false);
      for (FactId f : t.initial) init[f] = true;
      EXPECT_FALSE(std::all_of(t.goal.begin(), t.goal.end(),
                               [&](const Literal& l) { return init[l.fact] == l.value; }));
    }
  }
  EXPECT_EQ(problems, 526u);
}

// --- limits ----------------------------------------------------------------------------------

// One action of `params` parameters whose precondition is `pre` (over ?x1 ... ?xN), and a
// problem of `objects` objects: objects^params bindings to enumerate.
Domain wide_domain(int params, const std::string& pre) {
  std::string ps;
  for (int i = 1; i <= params; ++i) ps += " ?x" + std::to_string(i);
  return parse_domain(
      "(define (domain wide) (:requirements :adl)\n"
      "  (:predicates (p ?x) (q ?x))\n"
      "  (:action a :parameters (" +
          ps + ") :precondition " + pre + " :effect (and (p ?x1) (q ?x1))))",
      "wide.pddl");
}
Problem objects_problem(const Domain& d, int objects) {
  std::string os;
  for (int i = 1; i <= objects; ++i) os += " o" + std::to_string(i);
  return parse_problem(
      "(define (problem w) (:domain wide) (:objects" + os + ") (:init) (:goal (p o1)))", "w.pddl",
      d);
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Runs instantiate() under `limits`, expecting it to stop with `status` within `within` s.
void expect_stop(const Domain& d, const Problem& p, const InstantiateLimits& limits,
                 PlanStatus status, double within, const std::string& says = "") {
  const auto t0 = Clock::now();
  try {
    instantiate(d, p, nullptr, limits);
    ADD_FAILURE() << "instantiation was expected to stop at a limit";
  } catch (const LimitReached& e) {
    EXPECT_EQ(e.status(), status) << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
  EXPECT_LT(seconds_since(t0), within);
}

static_assert(!std::is_base_of_v<Error, LimitReached>, "a limit is no input error");

// Finding 7 of docs/fuzzing.md: 20^7 bindings, each relaxed-reachable (inequality and a
// negative literal only), ran for minutes into gigabytes under any limit.
TEST(InstantiateLimits, TimeLimitStopsABindingBlowUp) {
  const Domain d = wide_domain(7, "(and (not (= ?x1 ?x2)) (not (p ?x3)))");
  const Problem p = objects_problem(d, 20);
  InstantiateLimits limits;
  limits.time_limit_seconds = 0.3;
  expect_stop(d, p, limits, PlanStatus::kTimeLimit, 0.3 + 0.7,
              "instantiation reached the time limit of 0.3 s");
  limits.time_limit_seconds = 0.000412;  // what is left of a closed loop's time, say
  expect_stop(d, p, limits, PlanStatus::kTimeLimit, 0.5, "the time limit of 0.000412 s");
}

TEST(InstantiateLimits, TimeLimitStopsBindingsThatAreNeverTrue) {
  // 20^8 bindings, all rejected by equality: nothing is stored, the enumeration is the cost.
  const Domain d = wide_domain(8, "(not (= ?x1 ?x1))");
  const Problem p = objects_problem(d, 20);
  InstantiateLimits limits;
  limits.time_limit_seconds = 0.3;
  limits.memory_limit_bytes = std::size_t{16} << 20;
  expect_stop(d, p, limits, PlanStatus::kTimeLimit, 0.3 + 0.7);
}

TEST(InstantiateLimits, TimeLimitStopsAQuantifierExpansion) {
  // One binding whose precondition quantifies over 20^7 tuples, all true.
  const Domain d = wide_domain(1, "(forall (?a ?b ?c ?e ?f ?g ?h) (not (q ?h)))");
  const Problem p = objects_problem(d, 20);
  InstantiateLimits limits;
  limits.time_limit_seconds = 0.3;
  expect_stop(d, p, limits, PlanStatus::kTimeLimit, 0.3 + 0.7);
}

TEST(InstantiateLimits, MemoryLimitStopsABindingBlowUp) {
  const Domain d = wide_domain(7, "(and (not (= ?x1 ?x2)) (not (p ?x3)))");
  const Problem p = objects_problem(d, 20);
  InstantiateLimits limits;
  limits.memory_limit_bytes = std::size_t{32} << 20;
  expect_stop(d, p, limits, PlanStatus::kMemoryLimit, 10.0);
}

TEST(InstantiateLimits, NoTimeLeftStopsAtOnce) {
  const Domain d = load_domain(test::ipc("blocks/domain.pddl"));
  const Problem p = load_problem(test::ipc("blocks/probBLOCKS-4-0.pddl"), d);
  InstantiateLimits limits;
  limits.time_limit_seconds = 0;
  expect_stop(d, p, limits, PlanStatus::kTimeLimit, 0.5, "the time limit of 0 s");
}

// The memory estimate depends on the task only: a limit of exactly the reported estimate lets
// the task through with the same result, one byte less stops it, on every run.
TEST(InstantiateLimits, MemoryEstimateIsDeterministic) {
  for (const auto& [dir, file] :
       std::vector<std::pair<std::string, std::string>>{{"logistics00", "probLOGISTICS-5-0.pddl"},
                                                        {"miconic-simpleadl", "s3-0.pddl"},
                                                        {"depot", "p01.pddl"}}) {
    SCOPED_TRACE(dir + "/" + file);
    const Domain d = load_domain(test::ipc(dir + "/domain.pddl"));
    const Problem p = load_problem(test::ipc(dir + "/" + file), d);
    InstantiateStats s1, s2;
    const GroundTask unlimited = instantiate(d, p, &s1);
    instantiate(d, p, &s2);
    ASSERT_GT(s1.estimated_bytes, 0u);
    EXPECT_EQ(s1.estimated_bytes, s2.estimated_bytes);
    InstantiateLimits limits;
    limits.time_limit_seconds = 60;
    limits.memory_limit_bytes = s1.estimated_bytes;
    const GroundTask limited = instantiate(d, p, nullptr, limits);
    EXPECT_EQ(limited.fact_names, unlimited.fact_names);
    ASSERT_EQ(limited.operators.size(), unlimited.operators.size());
    for (std::size_t i = 0; i < limited.operators.size(); ++i)
      EXPECT_EQ(limited.operators[i].ipc_string(), unlimited.operators[i].ipc_string());
    limits.memory_limit_bytes = s1.estimated_bytes - 1;
    expect_stop(d, p, limits, PlanStatus::kMemoryLimit, 10.0);
  }
}

}  // namespace
}  // namespace pileplan::planner
