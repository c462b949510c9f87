// The plugin tests' domain: the pile domain's shape under other names (`scoop` must not run
// while ?a may hold ?x up from above), so that nothing in the planner can lean on "supp".
#pragma once

namespace pileplan::test {

inline constexpr const char* kKitchenDomain = R"((define (domain kitchen)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions)
  (:types thing gripper)
  (:predicates (rests ?x - object ?y - object) (idle ?g - gripper) (gone ?t - thing))
  (:uncertain (rests ?x ?y) :at-risk ?y :free-hand idle)
  (:action scoop
    :parameters (?a - thing ?g - gripper)
    :precondition (and (idle ?g) (forall (?x - thing) (not (rests ?a ?x))))
    :effect (and (gone ?a) (not (idle ?g)))))
)";

}  // namespace pileplan::test
