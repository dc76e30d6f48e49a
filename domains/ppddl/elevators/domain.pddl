; An elevators-like domain, written here for rmdp (not a competition's file), in the spirit of the
; IPPC-2006 elevators: cars move between floors and carry people to the floors they want.
;
; A move takes the car one floor up or down with probability 0.8; otherwise it stalls, and a
; stalled car jams half the time. A jammed car does not move and takes nobody in; a member of
; staff in the car or on its floor frees it, half the time. An attendant is a passenger who is
; also staff (two supertypes). Opening the doors lets out every passenger who wants that floor.
; At most two people ride in a car. Moving costs 1, a repair 2, a delivery earns 10.
(define (domain elevators)
  (:requirements :typing :negative-preconditions :equality :disjunctive-preconditions
                 :existential-preconditions :universal-preconditions :conditional-effects
                 :probabilistic-effects :rewards)
  (:types floor elevator person - object
          passenger staff - person
          attendant - (either passenger staff))
  (:constants ground - floor)
  (:predicates (at ?x - (either elevator person) ?f - floor)
               (above ?upper ?lower - floor)
               (wants ?p - passenger ?f - floor)
               (inside ?p - person ?e - elevator)
               (delivered ?p - passenger)
               (jammed ?e - elevator))

  (:action move
    :parameters (?e - elevator ?from ?to - floor)
    :precondition (and (at ?e ?from) (not (jammed ?e))
                       (or (above ?from ?to) (above ?to ?from)))
    :effect (and (decrease (reward) 1)
                 (probabilistic 0.8 (and (not (at ?e ?from)) (at ?e ?to))
                                0.2 (probabilistic 0.5 (jammed ?e)))))

  (:action board
    :parameters (?p - passenger ?e - elevator ?f - floor)
    :precondition (and (at ?p ?f) (at ?e ?f) (not (jammed ?e))
                       (not (exists (?q ?r - person)
                              (and (inside ?q ?e) (inside ?r ?e) (not (= ?q ?r))))))
    :effect (and (inside ?p ?e) (not (at ?p ?f))))

  (:action open-doors
    :parameters (?e - elevator ?f - floor)
    :precondition (and (at ?e ?f) (exists (?p - passenger) (and (inside ?p ?e) (wants ?p ?f))))
    :effect (forall (?p - passenger)
              (when (and (inside ?p ?e) (wants ?p ?f))
                (and (not (inside ?p ?e)) (delivered ?p) (increase (reward) 10)))))

  (:action repair
    :parameters (?s - staff ?e - elevator ?f - floor)
    :precondition (and (jammed ?e) (at ?e ?f) (or (inside ?s ?e) (at ?s ?f)))
    :effect (and (decrease (reward) 2)
                 (probabilistic 0.5 (not (jammed ?e))))))
