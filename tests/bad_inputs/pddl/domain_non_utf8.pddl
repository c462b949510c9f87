(define (domain d)
  (:requirements :strips)
  ÿþÃ
  (:predicates (p ?x))
  (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))
