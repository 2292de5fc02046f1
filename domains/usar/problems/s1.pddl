; S1 (paper, section 6): Commander Z really needs a medkit; there should be one
; in the room the robot is in (room1). The open goal has no quantifier: it is
; restricted to that room. Commander Z is in the room with the green door.
(define (problem usar-s1)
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
    (at cmdrZ room2)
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
    (sense ?mk - medkit
      (lookedfor ?mk room1)
      (and (hascolor ?mk white) (hassymbol ?mk redcross) (hasshape ?mk box))
      (:goal (has cmdrZ ?mk) [100] - soft)))
  (:metric maximize (- 0 (total-time))))
