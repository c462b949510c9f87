; The pile domain: push and lift as in Kartmann et al., RA-L 2018, Listing 1, plus what
; clearing a pile needs (putting a held object away, two hands, static surfaces).
;
; (supp ?x ?y): ?x supports ?y, a fact of the support graph. Supporters are objects, static
; surfaces (the table) or hands (a hand holding an object supports it).
; Lifting an object removes every support it has, and is allowed only when it supports nothing
; (nothing may be left resting on it): the precondition (not (supp ?a ?x)) for every ?x is what
; makes a step unsafe when one of those atoms is uncertain.
(define (domain pile)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions
                 :conditional-effects)
  (:types entity - object
          item surface hand - entity)
  (:predicates (supp ?x - entity ?y - entity)
               (holding ?h - hand ?o - item)
               (free ?h - hand)
               (away ?o - item)
               (pushed ?o - item))

  ; Push object ?a on object ?b with hand ?h: ?a slides on its supporter; support is unchanged.
  (:action push
    :parameters (?a - item ?b - entity ?h - hand)
    :precondition (and (supp ?b ?a) (not (supp ?a ?b)) (free ?h) (not (away ?a)))
    :effect (pushed ?a))

  ; Lift object ?a from ?b with hand ?h.
  (:action lift
    :parameters (?a - item ?b - entity ?h - hand)
    :precondition (and (supp ?b ?a) (not (supp ?a ?b)) (free ?h)
                       (forall (?x - entity) (not (supp ?a ?x))))
    :effect (and (forall (?x - entity) (not (supp ?x ?a)))
                 (supp ?h ?a) (holding ?h ?a) (not (free ?h))))

  ; Put a held object away (off the pile, e.g. into a box beside the table).
  (:action put-away
    :parameters (?h - hand ?a - item)
    :precondition (holding ?h ?a)
    :effect (and (not (holding ?h ?a)) (not (supp ?h ?a)) (free ?h) (away ?a))))

%%%%
; The Fig. 1 scene of examples/scenes/fig1_coffee_filters.json as a plain problem (certain edges only).
(define (problem fig1)
  (:domain pile)
  (:objects table - surface box_1 box_2 container filters sugar cup - item left right - hand)
  (:init (supp table box_1) (supp table box_2) (supp table sugar) (supp table cup)
         (supp box_1 container) (supp container filters) (supp box_2 filters)
         (free left) (free right))
  (:goal (and (away filters) (away container) (away box_1) (away box_2) (away sugar) (away cup))))
