(define (domain d) ; a comment (
  (:predicates (p)
