; Three floors and one car; two passengers and an attendant. No member of staff waits on a
; floor, so a car that jams with nobody able to repair it may strand its riders (a dead end).
(define (problem p01)
  (:domain elevators)
  (:objects f1 f2 - floor
            e1 - elevator
            p1 p2 - passenger
            a1 - attendant)
  (:init (above f1 ground) (above f2 f1)
         (at e1 ground)
         (at p1 ground) (wants p1 f2)
         (at p2 f2) (wants p2 ground)
         (at a1 f1) (wants a1 f2))
  (:goal (forall (?p - passenger) (delivered ?p)))
  (:metric maximize (reward)))
