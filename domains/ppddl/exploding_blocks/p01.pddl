; Exploding blocks world, as the IPPC-2008 probabilistic track described it (after Littman and
; Weissman; modified for the competitions by Bonet). Written here from that description; as in the
; competition's files, the domain and the problem are in one file.
;
; Blocks are stacked as in the blocks world, but putting a block down may detonate it: put on the
; table, a block that has not yet detonated detonates with probability 2/5 and destroys the table;
; put on another block, with probability 1/10, destroying that block. A block detonates at most
; once. Nothing can be put on a destroyed block or table, and a destroyed block cannot be picked
; up. Good plans avoid the table, whose risk is higher.
;
; The competition's put-on-block had no (not (= ?b1 ?b2)); since a held block stays clear and
; mdpsim lets two parameters take the same object, a block could be put on itself. This version
; forbids it with (= ...).
(define (domain exploding-blocksworld)
  (:requirements :typing :conditional-effects :probabilistic-effects :equality :rewards)
  (:types block)
  (:predicates (on ?b1 ?b2 - block) (on-table ?b - block) (clear ?b - block)
               (holding ?b - block) (emptyhand)
               (no-detonated ?b - block) (no-destroyed ?b - block) (no-destroyed-table))

  (:action pick-up
    :parameters (?b1 ?b2 - block)
    :precondition (and (emptyhand) (clear ?b1) (on ?b1 ?b2) (no-destroyed ?b1))
    :effect (and (holding ?b1) (clear ?b2) (not (emptyhand)) (not (on ?b1 ?b2))))

  (:action pick-up-from-table
    :parameters (?b - block)
    :precondition (and (emptyhand) (clear ?b) (on-table ?b) (no-destroyed ?b))
    :effect (and (holding ?b) (not (emptyhand)) (not (on-table ?b))))

  (:action put-down
    :parameters (?b - block)
    :precondition (and (holding ?b) (no-destroyed-table))
    :effect (and (emptyhand) (on-table ?b) (not (holding ?b))
                 (probabilistic 2/5 (when (no-detonated ?b)
                                      (and (not (no-destroyed-table)) (not (no-detonated ?b)))))))

  (:action put-on-block
    :parameters (?b1 ?b2 - block)
    :precondition (and (holding ?b1) (clear ?b2) (no-destroyed ?b2) (not (= ?b1 ?b2)))
    :effect (and (emptyhand) (on ?b1 ?b2) (not (holding ?b1)) (not (clear ?b2))
                 (probabilistic 1/10 (when (no-detonated ?b1)
                                       (and (not (no-destroyed ?b2)) (not (no-detonated ?b1))))))))

; Three blocks: b1 on b2; build the tower b2 on b3 on b1.
(define (problem p01)
  (:domain exploding-blocksworld)
  (:objects b1 b2 b3 - block)
  (:init (emptyhand) (no-destroyed-table) (on b1 b2) (on-table b2) (on-table b3)
        (clear b1) (clear b3) (no-detonated b1) (no-destroyed b1) (no-detonated b2)
        (no-destroyed b2) (no-detonated b3) (no-destroyed b3))
  (:goal (and (on b2 b3) (on b3 b1)))
  (:goal-reward 1)
  (:metric maximize (reward)))
