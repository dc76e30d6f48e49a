; Two problems of two_routes.pddl in one file: --problem-name picks one.
(define (problem start-at-a)
  (:domain two-routes)
  (:objects a b g - place)
  (:init (at a) (risky a g) (safe a b) (safe b g))
  (:goal (at g)))

(define (problem start-at-b)
  (:domain two-routes)
  (:objects a b g - place)
  (:init (at b) (risky a g) (safe a b) (safe b g))
  (:goal (at g)))
