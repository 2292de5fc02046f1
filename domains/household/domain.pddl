; A household robot: it walks between rooms, opens and closes cupboards and
; drawers, searches them for things, takes things out, puts them into
; containers or onto surfaces, wipes surfaces clean and brings things to
; people. Durations are seconds of simulated time; walking takes the map's
; distances, (distance ?a ?b).
;
; `search` is the sensing action of open-world goals: it looks inside one
; open container for one thing and, optimistically, finds it there
; ((inside ?t ?c)); its closure is (searched ?t ?c). The simulator decides
; from the building's hidden truth what the robot really finds.
;
; walkalong is the sensing action for the room at a hallway's end, when the
; robot does not know which room that is: walking the hallway to its end
; closes the world for one endroom and one hallway ((walked ?e ?h)) and,
; optimistically, finds a room there ((endof ?e ?h)); the map's topology
; says which room ends the hallway.
;
; (hascolor ?t ?c) is no action's: the goal mappings' descriptions of what is
; sought ("a white cup") and the map's `color` attributes use it.
;
; The map's vocabulary (docs/map-format.md): (at ?x ?l) for where a line
; puts something, (connected ?a ?b) and (distance ?a ?b) for passages, the
; types robot, human, item, room and hallway.

(define (domain household)
  (:requirements :typing :durative-actions :numeric-fluents :negative-preconditions)

  (:types
    location locatable color - object
    room hallway - location
    endroom - room
    robot human item furniture - locatable
    container surface - furniture
    cup plate towel book - item)

  (:predicates
    (at ?x - locatable ?l - location)
    (connected ?a - location ?b - location)
    (holding ?r - robot ?t - item)
    (handempty ?r - robot)
    (has ?h - human ?t - item)
    (closed ?c - container)
    (inside ?t - item ?c - container)
    (ontop ?t - item ?s - surface)
    (searched ?t - item ?c - container)
    (wiped ?s - surface)
    (hascolor ?t - item ?c - color)
    (endof ?e - room ?h - hallway)
    (walked ?e - endroom ?h - hallway))

  (:functions
    (distance ?a - location ?b - location) - number)

  (:durative-action go
    :parameters (?r - robot ?from - location ?to - location)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?r ?from))
                    (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?r ?from)))
                 (at end (at ?r ?to))))

  (:durative-action walkalong
    :parameters (?r - robot ?e - endroom ?h - hallway)
    :duration (= ?duration 3)
    :condition (and (at start (not (walked ?e ?h)))
                    (over all (at ?r ?h)))
    :effect (and (at end (walked ?e ?h))
                 (at end (endof ?e ?h))))

  (:durative-action open
    :parameters (?r - robot ?c - container ?l - location)
    :duration (= ?duration 1)
    :condition (and (at start (closed ?c))
                    (over all (at ?r ?l))
                    (over all (at ?c ?l)))
    :effect (at end (not (closed ?c))))

  (:durative-action close
    :parameters (?r - robot ?c - container ?l - location)
    :duration (= ?duration 1)
    :condition (and (at start (not (closed ?c)))
                    (over all (at ?r ?l))
                    (over all (at ?c ?l)))
    :effect (at end (closed ?c)))

  (:durative-action search
    :parameters (?r - robot ?t - item ?c - container ?l - location)
    :duration (= ?duration 3)
    :condition (and (at start (not (searched ?t ?c)))
                    (over all (not (closed ?c)))
                    (over all (at ?r ?l))
                    (over all (at ?c ?l)))
    :effect (and (at end (searched ?t ?c))
                 (at end (inside ?t ?c))
                 (at end (at ?t ?l))))

  (:durative-action takeout
    :parameters (?r - robot ?t - item ?c - container ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (inside ?t ?c))
                    (at start (handempty ?r))
                    (over all (not (closed ?c)))
                    (over all (at ?r ?l))
                    (over all (at ?c ?l)))
    :effect (and (at start (not (handempty ?r)))
                 (at start (not (inside ?t ?c)))
                 (at start (not (at ?t ?l)))
                 (at end (holding ?r ?t))))

  (:durative-action pickup
    :parameters (?r - robot ?t - item ?s - surface ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (ontop ?t ?s))
                    (at start (handempty ?r))
                    (over all (at ?r ?l))
                    (over all (at ?s ?l)))
    :effect (and (at start (not (handempty ?r)))
                 (at start (not (ontop ?t ?s)))
                 (at start (not (at ?t ?l)))
                 (at end (holding ?r ?t))))

  (:durative-action putin
    :parameters (?r - robot ?t - item ?c - container ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (holding ?r ?t))
                    (over all (not (closed ?c)))
                    (over all (at ?r ?l))
                    (over all (at ?c ?l)))
    :effect (and (at end (not (holding ?r ?t)))
                 (at end (handempty ?r))
                 (at end (inside ?t ?c))
                 (at end (at ?t ?l))))

  (:durative-action puton
    :parameters (?r - robot ?t - item ?s - surface ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (holding ?r ?t))
                    (over all (at ?r ?l))
                    (over all (at ?s ?l)))
    :effect (and (at end (not (holding ?r ?t)))
                 (at end (handempty ?r))
                 (at end (ontop ?t ?s))
                 (at end (at ?t ?l))))

  (:durative-action wipe
    :parameters (?r - robot ?s - surface ?l - location)
    :duration (= ?duration 4)
    :condition (and (over all (handempty ?r))
                    (over all (at ?r ?l))
                    (over all (at ?s ?l)))
    :effect (at end (wiped ?s)))

  (:durative-action bring
    :parameters (?r - robot ?t - item ?h - human ?l - location)
    :duration (= ?duration 2)
    :condition (and (at start (holding ?r ?t))
                    (over all (at ?r ?l))
                    (over all (at ?h ?l)))
    :effect (and (at end (not (holding ?r ?t)))
                 (at end (handempty ?r))
                 (at end (has ?h ?t)))))
