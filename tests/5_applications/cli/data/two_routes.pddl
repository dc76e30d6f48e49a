; Two routes from a to g: a risky drive straight to g that gets there with probability 0.5 (and
; otherwise goes nowhere), and a safe detour through b. Every state can reach the goal, so the
; optimal probability of reaching it is 1 from the initial state.
(define (domain two-routes)
  (:requirements :strips :typing :probabilistic-effects)
  (:types place)
  (:predicates (at ?p - place) (risky ?from ?to - place) (safe ?from ?to - place))
  (:action risky-drive
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (risky ?from ?to))
    :effect (probabilistic 0.5 (and (not (at ?from)) (at ?to))))
  (:action safe-drive
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (safe ?from ?to))
    :effect (and (not (at ?from)) (at ?to))))
