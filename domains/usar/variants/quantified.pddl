; The USAR domain (../domain.pddl) written with ADL: disjunctive
; preconditions, universally and existentially quantified conditions and
; conditional effects. Same names, types and argument orders (briefs/USAR.md),
; and on the scenario maps the same behaviour, so the open-world planner must
; plan the same: tests/owq_variant.rs runs S1–S4 through owq with it.
;
; - move: passable either way round ((or (connected ?from ?to) (connected ?to ?from)));
; - pickup: the robot's hand is empty and it holds nothing
;   ((forall (?j - item) (not (holding ?r ?j))));
; - handover: the human is somewhere ((exists (?x - location) (at ?h ?x))) and
;   receives the item only where the robot is ((when (at ?h ?l) (has ?h ?i)));
; - lookfor: the sensing action, as in the base domain.

(define (domain usar)
  (:requirements :typing :durative-actions :numeric-fluents :negative-preconditions
                 :disjunctive-preconditions :quantified-preconditions :conditional-effects)

  (:types
    location locatable color symbol shape - object
    room hallway - location
    endroom - room
    robot human item - locatable
    medkit - item)

  (:predicates
    (at ?x - locatable ?l - location)
    (connected ?a - location ?b - location)
    (holding ?r - robot ?i - item)
    (handempty ?r - robot)
    (has ?h - human ?i - item)
    (lookedfor ?i - item ?l - room)
    (found ?i - item ?l - room)
    (hascolor ?i - item ?c - color)
    (hassymbol ?i - item ?s - symbol)
    (hasshape ?i - item ?s - shape)
    (doorcolor ?l - room ?c - color))

  (:functions
    (distance ?a - location ?b - location) - number)

  (:durative-action move
    :parameters (?r - robot ?from - location ?to - location)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?r ?from))
                    (over all (or (connected ?from ?to) (connected ?to ?from))))
    :effect (and (at start (not (at ?r ?from)))
                 (at end (at ?r ?to))))

  (:durative-action lookfor
    :parameters (?r - robot ?i - item ?l - room)
    :duration (= ?duration 5)
    :condition (and (at start (not (lookedfor ?i ?l)))
                    (over all (at ?r ?l)))
    :effect (and (at end (lookedfor ?i ?l))
                 (at end (found ?i ?l))
                 (at end (at ?i ?l))))

  (:durative-action pickup
    :parameters (?r - robot ?i - item ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (at ?i ?l))
                    (at start (handempty ?r))
                    (at start (forall (?j - item) (not (holding ?r ?j))))
                    (over all (at ?r ?l)))
    :effect (and (at start (not (handempty ?r)))
                 (at start (not (at ?i ?l)))
                 (at end (holding ?r ?i))))

  (:durative-action handover
    :parameters (?r - robot ?i - item ?h - human ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (holding ?r ?i))
                    (at start (exists (?x - location) (at ?h ?x)))
                    (over all (at ?r ?l))
                    (over all (at ?h ?l)))
    :effect (and (at end (not (holding ?r ?i)))
                 (at end (handempty ?r))
                 (at end (when (at ?h ?l) (has ?h ?i))))))
