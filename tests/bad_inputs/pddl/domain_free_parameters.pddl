; One action of 7 parameters constrained only by an inequality and a negative literal: over
; 20 objects every one of the 20^7 bindings is relaxed-reachable (fuzzing finding 7).
(define (domain free)
  (:requirements :strips :negative-preconditions :equality)
  (:predicates (p ?x))
  (:action a :parameters (?x1 ?x2 ?x3 ?x4 ?x5 ?x6 ?x7)
    :precondition (and (not (= ?x1 ?x2)) (not (p ?x3)))
    :effect (p ?x1)))
