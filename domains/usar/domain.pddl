; The urban search and rescue domain of the paper (Talamadupula et al.,
; "Planning for human-robot teaming in open worlds", sections 3, 5 and 6).
;
; A robot (cindy) moves between rooms and a hallway, looks for items,
; picks them up and hands them to humans. Durations are seconds of simulated
; time; move durations are the map's shortest-path distances, which the
; problem gives as (distance ?a ?b).
;
; lookfor is the sensing action of open-world quantified goals: it closes
; the world for one item and one room ((lookedfor ?i ?l)) and, optimistically,
; finds the item there ((found ?i ?l), (at ?i ?l)); the executive replans
; when the world says otherwise.
;
; walkalong is the sensing action for the room at a hallway's end, when the
; robot does not know which room that is: walking the hallway to its end
; closes the world for one endroom and one hallway ((walked ?e ?h)) and,
; optimistically, finds a room there ((endof ?e ?h)); the world's map says
; which room ends the hallway.
;
; lookatdoors is the sensing action for a room known by its door's colour,
; when the robot does not know the doors' colours: standing in a hallway,
; it looks at the doors that open onto it, which closes the world for one
; room, colour and hallway ((doorslooked ?l ?c ?h)) and, optimistically,
; finds a door of that colour there ((doorcolor ?l ?c), (opensonto ?l ?h));
; the world's map says which doors open onto the hallway and their colours.
;
; Names and argument orders are the vocabulary contract shared with the
; simulator and the planner (briefs/USAR.md): extend, never rename.

(define (domain usar)
  (:requirements :typing :durative-actions :numeric-fluents :negative-preconditions)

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
    (doorcolor ?l - room ?c - color)
    (endof ?e - room ?h - hallway)
    (walked ?e - endroom ?h - hallway)
    (opensonto ?l - room ?h - location)
    (doorslooked ?l - room ?c - color ?h - hallway))

  (:functions
    (distance ?a - location ?b - location) - number)

  (:durative-action move
    :parameters (?r - robot ?from - location ?to - location)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?r ?from))
                    (over all (connected ?from ?to)))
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

  (:durative-action walkalong
    :parameters (?r - robot ?e - endroom ?h - hallway)
    :duration (= ?duration 3)
    :condition (and (at start (not (walked ?e ?h)))
                    (over all (at ?r ?h)))
    :effect (and (at end (walked ?e ?h))
                 (at end (endof ?e ?h))))

  (:durative-action lookatdoors
    :parameters (?r - robot ?l - room ?c - color ?h - hallway)
    :duration (= ?duration 2)
    :condition (and (at start (not (doorslooked ?l ?c ?h)))
                    (over all (at ?r ?h)))
    :effect (and (at end (doorslooked ?l ?c ?h))
                 (at end (doorcolor ?l ?c))
                 (at end (opensonto ?l ?h))))

  (:durative-action pickup
    :parameters (?r - robot ?i - item ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (at ?i ?l))
                    (at start (handempty ?r))
                    (over all (at ?r ?l)))
    :effect (and (at start (not (handempty ?r)))
                 (at start (not (at ?i ?l)))
                 (at end (holding ?r ?i))))

  (:durative-action handover
    :parameters (?r - robot ?i - item ?h - human ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (holding ?r ?i))
                    (over all (at ?r ?l))
                    (over all (at ?h ?l)))
    :effect (and (at end (not (holding ?r ?i)))
                 (at end (handempty ?r))
                 (at end (has ?h ?i)))))
