(define (domain d)
  (:requirements :strips :typing)
  (:types a - b
          b - c
          c - a)
  (:predicates (p ?x - a))
  (:action act :parameters (?x - a) :precondition (p ?x) :effect (not (p ?x))))
