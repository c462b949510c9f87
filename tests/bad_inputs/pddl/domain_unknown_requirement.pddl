(define (domain d)
  (:requirements :strips :time-travel)
  (:predicates (p))
  (:action act :parameters () :precondition (p) :effect (not (p))))
