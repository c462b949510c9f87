(define (domain d)
  (:requirements :strips)
  (:predicates (p ?x))
  (:action act :parameters (?x) :precondition (p ?z) :effect (not (p ?x))))
