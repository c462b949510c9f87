// Fuzz target: the plan-file reader and the plan validator.
// Input: a domain, "%%%%", a problem, "%%%%", a plan. An input without a separator is a plan for
// a small built-in blocks-world task, so that the plan reader is fuzzed on its own too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "pileplan/error.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/validate.h"

namespace {

constexpr const char* kBlocksDomain = R"((define (domain blocks)
  (:requirements :strips :typing :negative-preconditions :equality :action-costs)
  (:types block)
  (:predicates (on ?x - block ?y - block) (ontable ?x - block) (clear ?x - block)
               (handempty) (holding ?x - block))
  (:functions (total-cost) - number)
  (:action pick-up :parameters (?x - block)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)
                 (increase (total-cost) 1)))
  (:action put-down :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)
                 (increase (total-cost) 1)))
  (:action stack :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y) (not (= ?x ?y)))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)
                 (increase (total-cost) 2)))
  (:action unstack :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y))
                 (increase (total-cost) 2))))
)";

constexpr const char* kBlocksProblem = R"((define (problem three) (:domain blocks)
  (:objects a b c - block)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty) (= (total-cost) 0))
  (:goal (and (on a b) (on b c)))
  (:metric minimize (total-cost)))
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::planner;
  static const Domain blocks_domain = parse_domain(kBlocksDomain, "blocks-domain.pddl");
  static const Problem blocks_problem =
      parse_problem(kBlocksProblem, "blocks-problem.pddl", blocks_domain);
  const auto parts = pileplan::fuzz::split_parts(data, size, 3);
  try {
    if (parts.size() == 1) {
      const auto plan = parse_plan(parts[0], "plan.txt");
      (void)validate_plan(blocks_domain, blocks_problem, plan);
      return 0;
    }
    if (parts.size() < 3) return 0;
    const Domain domain = parse_domain(parts[0], "domain.pddl");
    const Problem problem = parse_problem(parts[1], "problem.pddl", domain);
    const auto plan = parse_plan(parts[2], "plan.txt");
    (void)validate_plan(domain, problem, plan);
  } catch (const pileplan::Error&) {
    // Rejected input.
  }
  return 0;
}
