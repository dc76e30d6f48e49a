; Triangle tire world, as the IPPC-2006 and IPPC-2008 probabilistic tracks described it (Little
; and Thiebaux, "Probabilistic planning vs. replanning", 2007). Written here from that description.
;
; A car drives along one-way roads from the triangle's corner l-1-1 to the corner at the other end
; of its base. Each move leaves it with a flat tire with probability 1/2; it cannot move on a flat
; tire. Spare tires lie at some locations: the car loads one (it carries at most one) and changes
; the flat tire with it. A flat tire with no spare to hand is a dead end. The short road along the
; base has no spare; the long road along the triangle's two other edges has a spare at every
; location, so following it reaches the goal with probability 1.
(define (domain triangle-tire)
  (:requirements :typing :strips :equality :probabilistic-effects :rewards)
  (:types location)
  (:predicates (vehicle-at ?loc - location)
               (spare-in ?loc - location)
               (road ?from ?to - location)
               (not-flattire)
               (hasspare))

  (:action move-car
    :parameters (?from - location ?to - location)
    :precondition (and (vehicle-at ?from) (road ?from ?to) (not-flattire))
    :effect (and (vehicle-at ?to) (not (vehicle-at ?from))
                 (probabilistic 0.5 (not (not-flattire)))))

  (:action loadtire
    :parameters (?loc - location)
    :precondition (and (vehicle-at ?loc) (spare-in ?loc))
    :effect (and (hasspare) (not (spare-in ?loc))))

  (:action changetire
    :precondition (hasspare)
    :effect (and (not (hasspare)) (not-flattire))))
