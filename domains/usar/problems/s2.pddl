; S2 (paper, section 3): there should be a medkit in the room at the end of the
; hallway (type endroom); where Commander Z is, is unknown, so his delivery
; goal cannot be planned yet and finding the medkit pays on its own.
(define (problem usar-s2)
  (:domain usar)
  (:requirements :open-world-goals :soft-goals)
  (:objects
    cindy - robot
    cmdrX cmdrZ - human
    hall - hallway
    room1 room2 room3 - room
    room4 - endroom
    white green blue red - color
    redcross - symbol
    box - shape)
  (:init
    (at cindy room1)
    (handempty cindy)
    (at cmdrX room1)
    (doorcolor room1 white)
    (doorcolor room2 green)
    (doorcolor room3 blue)
    (doorcolor room4 red)
    (connected room1 hall) (connected hall room1)
    (= (distance room1 hall) 4) (= (distance hall room1) 4)
    (connected room2 hall) (connected hall room2)
    (= (distance room2 hall) 6) (= (distance hall room2) 6)
    (connected room3 hall) (connected hall room3)
    (= (distance room3 hall) 8) (= (distance hall room3) 8)
    (connected room4 hall) (connected hall room4)
    (= (distance room4 hall) 12) (= (distance hall room4) 12))
  (:open
    (forall ?r - endroom
      (sense ?mk - medkit
        (lookedfor ?mk ?r)
        (and (hascolor ?mk white) (hassymbol ?mk redcross) (hasshape ?mk box))
        (:goal (found ?mk ?r) [50] - soft
               (has cmdrZ ?mk) [100] - soft))))
  (:metric maximize (- 0 (total-time))))
