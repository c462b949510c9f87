; The Fig. 1 scene of examples/scenes/fig1_coffee_filters.json as a plain problem (certain edges only).
(define (problem fig1)
  (:domain pile)
  (:objects table - surface box_1 box_2 container filters sugar cup - item left right - hand)
  (:init (supp table box_1) (supp table box_2) (supp table sugar) (supp table cup)
         (supp box_1 container) (supp container filters) (supp box_2 filters)
         (free left) (free right))
  (:goal (and (away filters) (away container) (away box_1) (away box_2) (away sugar) (gone cup))))
