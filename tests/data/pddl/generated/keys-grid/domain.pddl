; A robot on a grid of rooms. Some doors are locked; a locked door opens with a key of its
; colour, which lies somewhere on the grid. The robot carries one key at a time. Goals put
; keys and the robot at given places. Written for pileplan's planner benchmarks (landmarks:
; every locked door on the only way to a goal makes its key a landmark).
(define (domain keys-grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types place key colour)
  (:predicates (at-robot ?p - place) (at ?k - key ?p - place) (holding ?k - key)
               (hand-free) (conn ?a ?b - place) (locked ?a ?b - place)
               (lock-colour ?a ?b - place ?c - colour) (key-colour ?k - key ?c - colour))
  (:action move
    :parameters (?a ?b - place)
    :precondition (and (at-robot ?a) (conn ?a ?b) (not (locked ?a ?b)))
    :effect (and (not (at-robot ?a)) (at-robot ?b)))
  (:action unlock
    :parameters (?a ?b - place ?k - key ?c - colour)
    :precondition (and (at-robot ?a) (conn ?a ?b) (locked ?a ?b) (holding ?k)
                       (key-colour ?k ?c) (lock-colour ?a ?b ?c))
    :effect (and (not (locked ?a ?b)) (not (locked ?b ?a))))
  (:action pick
    :parameters (?k - key ?p - place)
    :precondition (and (at-robot ?p) (at ?k ?p) (hand-free))
    :effect (and (holding ?k) (not (at ?k ?p)) (not (hand-free))))
  (:action drop
    :parameters (?k - key ?p - place)
    :precondition (and (at-robot ?p) (holding ?k))
    :effect (and (at ?k ?p) (hand-free) (not (holding ?k)))))
