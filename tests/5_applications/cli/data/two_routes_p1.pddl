; The problem of two_routes.pddl: start in a, reach g.
(define (problem two-routes-1)
  (:domain two-routes)
  (:objects a b g - place)
  (:init (at a) (risky a g) (safe a b) (safe b g))
  (:goal (at g)))
