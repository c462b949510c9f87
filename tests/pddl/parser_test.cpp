// Parser tests: every supported construct, every error with its line and column.
#include <gtest/gtest.h>

#include <utility>

#include "pddl_test_util.h"

namespace pileplan::planner {
namespace {

using test::expect_error_at;

// Line and column (1-based) of the first occurrence of `marker` in `text`.
std::pair<int, int> pos_of(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  int line = 1, col = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

void expect_domain_error(const std::string& text, const std::string& marker,
                         const std::string& needle) {
  const auto [line, col] = pos_of(text, marker);
  expect_error_at([&] { parse_domain(text, "d.pddl"); }, line, col, needle);
}

void expect_problem_error(const Domain& d, const std::string& text, const std::string& marker,
                          const std::string& needle) {
  const auto [line, col] = pos_of(text, marker);
  expect_error_at([&] { parse_problem(text, "p.pddl", d); }, line, col, needle);
}

const char* kBlocks = R"(; a comment before the domain
(define (domain BLOCKS)
  (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up
    :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x) (handempty)) ; trailing comment
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x))))
)";

TEST(PddlParser, StripsDomain) {
  const Domain d = parse_domain(kBlocks, "blocks.pddl");
  EXPECT_EQ(d.name, "blocks");
  EXPECT_EQ(d.file, "blocks.pddl");
  ASSERT_EQ(d.predicates.size(), 5u);
  EXPECT_EQ(d.predicates[0].name, "on");
  EXPECT_EQ(d.predicates[0].params.size(), 2u);
  EXPECT_EQ(d.predicates[3].params.size(), 0u);
  ASSERT_EQ(d.actions.size(), 1u);
  const Action& a = d.actions[0];
  EXPECT_EQ(a.name, "pick-up");
  EXPECT_EQ(a.num_parameters, 1);
  ASSERT_EQ(a.precondition.kind, Condition::Kind::And);
  ASSERT_EQ(a.precondition.children.size(), 3u);
  EXPECT_EQ(a.precondition.children[1].atom.predicate, d.find_predicate("ontable"));
  EXPECT_EQ(a.precondition.children[1].atom.args[0].kind, Term::Kind::Variable);
  ASSERT_EQ(a.effects.size(), 4u);
  EXPECT_FALSE(a.effects[0].add);
  EXPECT_TRUE(a.effects[3].add);
  EXPECT_EQ(a.effects[3].atom.predicate, d.find_predicate("holding"));
  EXPECT_FALSE(d.has_action_costs);
  EXPECT_EQ(a.pos.line, 5);
  EXPECT_EQ(a.pos.column, 12);
}

TEST(PddlParser, CaseInsensitiveNames) {
  const Domain d = parse_domain(
      "(DEFINE (DOMAIN Mixed) (:PREDICATES (On ?X ?y)) (:ACTION Go :PARAMETERS (?A ?b) "
      ":PRECONDITION (ON ?a ?B) :EFFECT (NOT (on ?A ?b))))",
      "m.pddl");
  EXPECT_EQ(d.name, "mixed");
  EXPECT_EQ(d.predicates[0].name, "on");
  EXPECT_EQ(d.actions[0].name, "go");
  EXPECT_EQ(d.actions[0].precondition.atom.args[1].index, 1);  // ?B is ?b
  const Problem p = parse_problem(
      "(define (problem P) (:domain MIXED) (:objects A B) (:init (ON a B)) (:goal (on B A)))",
      "p.pddl", d);
  ASSERT_EQ(p.init.size(), 1u);
  EXPECT_EQ(p.objects[p.init[0].args[0]].name, "a");
}

const char* kTyped = R"((define (domain typed)
  (:requirements :typing :equality :negative-preconditions :disjunctive-preconditions
                 :existential-preconditions :universal-preconditions :quantified-preconditions
                 :conditional-effects :adl)
  (:types truck car - vehicle
          vehicle place - object)
  (:constants depot - place)
  (:predicates (at ?v - vehicle ?p - place) (road ?a ?b - place) (fast ?v) (done))
  (:action drive
    :parameters (?v - vehicle ?from ?to - place)
    :precondition (and (at ?v ?from) (or (road ?from ?to) (road ?to ?from))
                       (not (= ?from ?to)) (imply (fast ?v) (not (at ?v depot)))
                       (exists (?x - place) (road ?x ?to))
                       (forall (?t - truck) (not (at ?t ?to))))
    :effect (and (not (at ?v ?from)) (at ?v ?to)
                 (forall (?c - car) (when (at ?c ?from) (and (not (at ?c ?from)) (at ?c ?to))))
                 (when (= ?to depot) (done)))))
)";

TEST(PddlParser, TypesQuantifiersAndConditionalEffects) {
  const Domain d = parse_domain(kTyped, "typed.pddl");
  ASSERT_EQ(d.types.size(), 5u);  // object, truck, car, vehicle, place
  const int truck = d.find_type("truck"), vehicle = d.find_type("vehicle");
  const int place = d.find_type("place");
  EXPECT_TRUE(d.is_subtype(truck, vehicle));
  EXPECT_TRUE(d.is_subtype(truck, 0));
  EXPECT_FALSE(d.is_subtype(vehicle, truck));
  EXPECT_FALSE(d.is_subtype(truck, place));
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].type, place);
  // (road ?a ?b - place): both typed; (fast ?v): untyped, object.
  EXPECT_EQ(d.predicates[1].params[0].type, place);
  EXPECT_EQ(d.predicates[2].params[0].type, 0);

  const Action& a = d.actions[0];
  EXPECT_EQ(a.num_parameters, 3);
  EXPECT_EQ(a.variables[0].type, vehicle);
  EXPECT_EQ(a.variables[2].type, place);
  const auto& pre = a.precondition.children;
  ASSERT_EQ(pre.size(), 6u);
  EXPECT_EQ(pre[1].kind, Condition::Kind::Or);
  EXPECT_EQ(pre[2].kind, Condition::Kind::Not);
  EXPECT_EQ(pre[2].children[0].kind, Condition::Kind::Equals);
  EXPECT_EQ(pre[3].kind, Condition::Kind::Imply);
  EXPECT_EQ(pre[3].children[1].children[0].atom.args[1].kind, Term::Kind::Object);
  EXPECT_EQ(pre[4].kind, Condition::Kind::Exists);
  ASSERT_EQ(pre[4].variables.size(), 1u);
  EXPECT_EQ(a.variables[pre[4].variables[0]].type, place);
  EXPECT_EQ(pre[5].kind, Condition::Kind::Forall);
  EXPECT_EQ(a.variables[pre[5].variables[0]].type, truck);

  ASSERT_EQ(a.effects.size(), 5u);
  EXPECT_TRUE(a.effects[0].variables.empty());
  EXPECT_EQ(a.effects[0].condition.kind, Condition::Kind::True);
  // The forall/when pair became two flattened conditional effects.
  EXPECT_EQ(a.effects[2].variables.size(), 1u);
  EXPECT_EQ(a.effects[2].condition.kind, Condition::Kind::Atom);
  EXPECT_FALSE(a.effects[2].add);
  EXPECT_TRUE(a.effects[3].add);
  EXPECT_EQ(a.effects[4].condition.kind, Condition::Kind::Equals);
  EXPECT_EQ(to_string(d, nullptr, a.precondition.children[4]), "(exists (?x) (road ?x ?to))");
}

TEST(PddlParser, ProblemWithIpcQuirks) {
  const Domain d = parse_domain(kTyped, "typed.pddl");
  const std::string text = R"((define (problem q) (:domain typed)
  (:objects t1 - truck c1 c2 - car depot a - place)  ; depot repeats the constant
  (:init (at t1 a) (road a depot) (at t1 a) (fast c1))
  (:goal (and (at t1 depot) (forall (?c - car) (at ?c depot))))))";
  const Problem p = parse_problem(text, "q.pddl", d);
  ASSERT_EQ(p.objects.size(), 5u);
  EXPECT_EQ(p.objects[0].name, "depot");  // domain constants first
  EXPECT_EQ(p.find_object("c2"), 3);
  EXPECT_EQ(p.init.size(), 3u);  // the duplicate is gone
  EXPECT_TRUE(std::is_sorted(p.init.begin(), p.init.end()));
  EXPECT_EQ(p.goal.kind, Condition::Kind::And);
  EXPECT_EQ(p.goal_variables.size(), 1u);
  EXPECT_FALSE(p.minimize_total_cost);
}

const char* kCosts = R"((define (domain costs)
  (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place))
  (:functions (total-cost) - number (dist ?a ?b - place) - number)
  (:action go :parameters (?a ?b - place) :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (dist ?a ?b))))
  (:action wait :parameters () :effect (increase (total-cost) 3)))
)";

TEST(PddlParser, ActionCosts) {
  const Domain d = parse_domain(kCosts, "c.pddl");
  EXPECT_TRUE(d.has_action_costs);
  ASSERT_EQ(d.actions[0].cost.size(), 1u);
  EXPECT_EQ(d.actions[0].cost[0].function, d.find_function("dist"));
  EXPECT_EQ(d.actions[1].cost[0].function, -1);
  EXPECT_EQ(d.actions[1].cost[0].constant, 3);
  EXPECT_EQ(d.actions[1].precondition.kind, Condition::Kind::True);
  const Problem p = parse_problem(R"((define (problem c1) (:domain costs) (:objects x y - place)
    (:init (at x) (= (total-cost) 0) (= (dist x y) 4) (= (dist y x) 5.0))
    (:goal (at y)) (:metric minimize (total-cost))))",
                                  "c1.pddl", d);
  EXPECT_TRUE(p.minimize_total_cost);
  const int dist = d.find_function("dist");
  EXPECT_EQ(p.function_values.at({dist, {0, 1}}), 4);
  EXPECT_EQ(p.function_values.at({dist, {1, 0}}), 5);
}

TEST(PddlParser, IpcDomainsParse) {
  for (const char* dir :
       {"blocks", "depot", "elevators-sat08-strips", "gripper", "logistics00", "miconic",
        "miconic-simpleadl", "mprime", "satellite", "visitall-sat11-strips"}) {
    SCOPED_TRACE(dir);
    const Domain d = load_domain(test::ipc(std::string(dir) + "/domain.pddl"));
    EXPECT_FALSE(d.actions.empty());
  }
}

// --- errors --------------------------------------------------------------------------------

const std::string kHead = "(define (domain d) (:predicates (p ?x) (q ?x ?y))\n";

TEST(PddlParserErrors, UnknownPredicate) {
  const std::string t = kHead + "(:action a :parameters (?x)\n  :precondition (r ?x)))";
  expect_domain_error(t, "r ?x", "unknown predicate 'r'");
}

TEST(PddlParserErrors, WrongArity) {
  const std::string t = kHead + "(:action a :parameters (?x)\n  :effect (q ?x)))";
  expect_domain_error(t, "(q ?x)))", "takes 2 arguments, got 1");
}

TEST(PddlParserErrors, UndeclaredVariable) {
  const std::string t = kHead + "(:action a :parameters (?x)\n  :precondition (q ?x ?y)))";
  expect_domain_error(t, "?y)))", "undeclared variable '?y'");
}

TEST(PddlParserErrors, UndeclaredConstant) {
  const std::string t = kHead + "(:action a :parameters (?x)\n  :precondition (q ?x b)))";
  expect_domain_error(t, "b)))", "undeclared constant 'b'");
}

TEST(PddlParserErrors, UndeclaredType) {
  const std::string t = "(define (domain d) (:types a)\n  (:predicates (p ?x - bb)))";
  expect_domain_error(t, "bb", "undeclared type 'bb'");
}

TEST(PddlParserErrors, EitherTypes) {
  const std::string t = "(define (domain d) (:types a b)\n (:predicates (p ?x - (either a b))))";
  expect_domain_error(t, "(either", "'either' types are not supported");
}

TEST(PddlParserErrors, TypeCycle) {
  const std::string t = "(define (domain d)\n  (:types a - b b - c c - a))";
  expect_domain_error(t, "a - b", "cycle in the type hierarchy");
}

TEST(PddlParserErrors, UnsupportedRequirement) {
  const std::string t = "(define (domain d)\n  (:requirements :strips :fluents))";
  expect_domain_error(t, ":fluents", "unsupported requirement ':fluents'");
}

TEST(PddlParserErrors, UnknownSection) {
  const std::string t = kHead + "  (:derived (p ?x) (q ?x ?x)))";
  expect_domain_error(t, ":derived", "unknown or unsupported domain section ':derived'");
}

TEST(PddlParserErrors, UnbalancedParentheses) {
  const std::string open = kHead + "(:action a :parameters (?x)\n  :effect (p ?x)";
  expect_domain_error(open, "(:action", "never closed");
  const std::string extra = kHead + ")\n )";
  expect_error_at([&] { parse_domain(extra, "d.pddl"); }, 3, 2, "')' without a matching '('");
}

TEST(PddlParserErrors, EmptyFile) {
  expect_error_at([] { parse_domain("", "e.pddl"); }, 1, 1, "empty file");
  expect_error_at([] { parse_domain("; only a comment\n\n", "e.pddl"); }, 1, 1, "empty file");
}

TEST(PddlParserErrors, DeepNesting) {
  std::string t = kHead + "(:action a :parameters (?x) :precondition ";
  for (int i = 0; i < 300; ++i) t += "(and ";
  t += "(p ?x)";
  for (int i = 0; i < 300; ++i) t += ")";
  t += "))";
  // The define is level 1, the action 2, so the 127th (and is the 129th open parenthesis.
  const auto [line, col] = pos_of(t, "(and ");
  expect_error_at([&] { parse_domain(t, "d.pddl"); }, line, col + 5 * 126,
                  "nested deeper than 128");
}

TEST(PddlParserErrors, BadActionCosts) {
  const std::string base =
      "(define (domain d) (:requirements :action-costs) (:predicates (p))\n"
      "  (:functions (total-cost) - number)\n";
  expect_domain_error(base + "  (:action a :effect (increase (total-cost) 2.5)))", "2.5",
                      "non-negative integer");
  expect_domain_error(base + "  (:action a :effect (increase (total-cost) -1)))", "-1",
                      "non-negative integer");
  expect_domain_error(base + "  (:action a :effect (increase (total-cost) (cost))))", "cost))",
                      "unknown function 'cost'");
  expect_domain_error(base + "  (:action a :effect (forall (?x) (increase (total-cost) 1))))",
                      "(increase", "inside 'forall' or 'when'");
}

TEST(PddlParserErrors, BadFluentValuesInProblem) {
  const Domain d = parse_domain(kCosts, "c.pddl");
  const std::string head = "(define (problem c1) (:domain costs) (:objects x y - place)\n";
  expect_problem_error(d, head + " (:init (= (dist x y) -4)) (:goal (at y)))", "-4",
                       "non-negative integers");
  expect_problem_error(d, head + " (:init (= (dist x y) 1.5)) (:goal (at y)))", "1.5",
                       "non-negative integers");
  expect_problem_error(d, head + " (:init (= (dist x z) 1)) (:goal (at y)))", "z)",
                       "undeclared object 'z'");
  expect_problem_error(d, head + " (:init) (:goal (at y)) (:metric maximize (total-cost)))",
                       "(:metric", "only ':metric minimize (total-cost)'");
}

TEST(PddlParserErrors, ProblemErrors) {
  const Domain d = parse_domain(kTyped, "typed.pddl");
  const std::string head =
      "(define (problem q) (:domain typed)\n  (:objects t1 - truck a - place)\n";
  expect_problem_error(d, head + "  (:init (at t1 b)) (:goal (done)))", "b))",
                       "undeclared object 'b'");
  expect_problem_error(d, head + "  (:init (parked t1)) (:goal (done)))", "parked",
                       "unknown predicate 'parked'");
  expect_problem_error(d, head + "  (:init (at t1)) (:goal (done)))", "(at t1)",
                       "takes 2 arguments, got 1");
  expect_problem_error(d, head + "  (:init) (:goal (at ?v a)))", "?v", "undeclared variable");
  expect_problem_error(d, head + "  (:init) (:goal (done)) (:constraints (done)))", ":constraints",
                       "unknown or unsupported problem section");
  expect_problem_error(d, "(define (problem q)\n  (:domain other) (:goal (done)))", "other",
                       "but the domain is 'typed'");
  expect_problem_error(d, "(define (problem q) (:domain typed)\n (:objects t1 - truck\n t1 - car))",
                       "t1 - car", "declared twice with different types");
  expect_problem_error(d, "(define (problem q) (:domain typed)\n (:objects x - lorry))", "lorry",
                       "undeclared type 'lorry'");
  expect_error_at([&] { parse_problem("", "p.pddl", d); }, 1, 1, "empty file");
}

// Names are ASCII letters, digits and - _ (plus ? : . + = < > * / for variables, keywords,
// numbers and operators): a NUL, a control byte, a byte that is not UTF-8, a non-ASCII
// character or a stray punctuation mark is reported at its own line and column.
TEST(PddlParserErrors, InvalidBytesInNames) {
  const std::string head = "(define (domain d)\n  (:predicates ";
  auto domain_with = [&](const std::string& name) {
    return head + name + " ?x))\n  (:action a :parameters (?x) :precondition (p ?x) :effect ()))";
  };
  // The byte after "(p" is on line 2, column 18.
  expect_error_at([&] { parse_domain(domain_with(std::string("(p\0q", 4)), "d.pddl"); }, 2, 18,
                  "invalid byte 0x00 (a control character) in a name");
  expect_error_at([&] { parse_domain(domain_with("(p\x01q"), "d.pddl"); }, 2, 18,
                  "invalid byte 0x01");
  expect_error_at([&] { parse_domain(domain_with("(p\x7fq"), "d.pddl"); }, 2, 18,
                  "invalid byte 0x7f");
  expect_error_at([&] { parse_domain(domain_with("(p\xff\xfe"), "d.pddl"); }, 2, 18,
                  "invalid byte 0xff (not UTF-8) in a name");
  // A lone continuation byte, an overlong '/', a truncated sequence, a UTF-16 surrogate.
  expect_error_at([&] { parse_domain(domain_with("(p\x80"), "d.pddl"); }, 2, 18,
                  "invalid byte 0x80 (not UTF-8)");
  expect_error_at([&] { parse_domain(domain_with("(p\xc0\xaf"), "d.pddl"); }, 2, 18,
                  "invalid byte 0xc0 (not UTF-8)");
  expect_error_at([&] { parse_domain(domain_with("(p\xc3"), "d.pddl"); }, 2, 18,
                  "invalid byte 0xc3 (not UTF-8)");
  expect_error_at([&] { parse_domain(domain_with("(p\xed\xa0\x80"), "d.pddl"); }, 2, 18,
                  "invalid byte 0xed (not UTF-8)");
  // Well-formed UTF-8 is named by its code point.
  expect_error_at([&] { parse_domain(domain_with("(caf\xc3\xa9"), "d.pddl"); }, 2, 20,
                  "non-ASCII character U+00E9 in a name");
  expect_error_at([&] { parse_domain(domain_with("(p\xf0\x9f\x98\x80"), "d.pddl"); }, 2, 18,
                  "non-ASCII character U+1F600");
  expect_error_at([&] { parse_domain(domain_with("(p#"), "d.pddl"); }, 2, 18,
                  "character '#' is not allowed in a name");
  expect_error_at([&] { parse_domain(domain_with("(p\"q\""), "d.pddl"); }, 2, 18,
                  "PDDL has no strings");
  // A bad byte at the start of a token and in a problem.
  const Domain d = parse_domain(domain_with("(p"), "d.pddl");
  expect_error_at(
      [&] {
        parse_problem(
            "(define (problem q) (:domain d)\n (:objects \xff"
            "a))",
            "p.pddl", d);
      },
      2, 12, "invalid byte 0xff");
}

TEST(PddlParser, CommentsMayHoldAnyUtf8) {
  const Domain d = parse_domain(
      "; caf\xc3\xa9 \xf0\x9f\x98\x80 and even \xff\xfe\n(define (domain d) ; \xe2\x82\xac\n"
      "  (:predicates (p ?x)))",
      "d.pddl");
  EXPECT_EQ(d.name, "d");
  ASSERT_EQ(d.predicates.size(), 1u);
  EXPECT_EQ(d.predicates[0].name, "p");
}

TEST(PddlParser, NamesKeepEveryAllowedCharacter) {
  const Domain d = parse_domain(
      "(define (domain D-1_x) (:requirements :action-costs)\n"
      "  (:predicates (At_2-b ?Pos-1_a)) (:functions (total-cost) - number)\n"
      "  (:action GO-2_x :parameters (?P_1) :precondition (At_2-b ?P_1)\n"
      "    :effect (and (not (At_2-b ?P_1)) (increase (total-cost) 5.0))))",
      "d.pddl");
  EXPECT_EQ(d.name, "d-1_x");
  EXPECT_EQ(d.predicates[0].name, "at_2-b");
  EXPECT_EQ(d.actions[0].name, "go-2_x");
  EXPECT_EQ(d.actions[0].cost[0].constant, 5);
}

TEST(PddlParserErrors, ErrorTextHasFileLineColumn) {
  try {
    parse_domain(kHead + "(:action a :parameters (?x)\n  :precondition (r ?x)))", "dom.pddl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "dom.pddl:3:18: error: unknown predicate 'r'");
  }
}

TEST(PddlParserErrors, UnreadableFile) {
  try {
    load_domain("/nonexistent/domain.pddl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "/nonexistent/domain.pddl");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace pileplan::planner
