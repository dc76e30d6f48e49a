; Four floors and two cars; three passengers, an attendant, and a member of staff on the first
; floor.
(define (problem p02)
  (:domain elevators)
  (:objects f1 f2 f3 - floor
            e1 e2 - elevator
            p1 p2 p3 - passenger
            a1 - attendant
            s1 - staff)
  (:init (above f1 ground) (above f2 f1) (above f3 f2)
         (at e1 ground) (at e2 f3)
         (at p1 ground) (wants p1 f3)
         (at p2 f3) (wants p2 ground)
         (at p3 f1) (wants p3 f2)
         (at a1 f2) (wants a1 ground)
         (at s1 f1))
  (:goal (forall (?p - passenger) (delivered ?p)))
  (:metric maximize (reward)))
