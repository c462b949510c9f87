(define (domain d)
  (:requirements :strips)
  (:predicates (p ?x ?y))
  (:action act :parameters (?x) :precondition (p ?x) :effect (not (p ?x ?x))))
