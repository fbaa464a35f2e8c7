format: anyskill-prompts
version: 1
name: heldout
description: 'A larger held-out instruction set for benchmarking: 100 instructions written for this project, none of them in the training sets of prompts/ or in prompts/eval.yaml. Texts are kept as written: enhance them with `anyskill prompts enhance` to compare backends.'
texts:
- id: heldout-001
  weight: 1.0
  text: hitchhike with the right thumb out
  category: gesture
  source: anyskill
- id: heldout-002
  weight: 1.0
  text: hail a taxi with the left arm
  category: gesture
  source: anyskill
- id: heldout-003
  weight: 1.0
  text: tap the wrist to ask for the time
  category: gesture
  source: anyskill
- id: heldout-004
  weight: 1.0
  text: cup a hand behind the ear to listen
  category: gesture
  source: anyskill
- id: heldout-005
  weight: 1.0
  text: wag a finger to say no
  category: gesture
  source: anyskill
- id: heldout-006
  weight: 1.0
  text: put a finger to the lips to ask for silence
  category: gesture
  source: anyskill
- id: heldout-007
  weight: 1.0
  text: rub the belly after a big meal
  category: gesture
  source: anyskill
- id: heldout-008
  weight: 1.0
  text: wipe sweat from the forehead
  category: gesture
  source: anyskill
- id: heldout-009
  weight: 1.0
  text: shade the eyes and look into the distance
  category: gesture
  source: anyskill
- id: heldout-010
  weight: 1.0
  text: count on the fingers of the right hand
  category: gesture
  source: anyskill
- id: heldout-011
  weight: 1.0
  text: applaud slowly
  category: gesture
  source: anyskill
- id: heldout-012
  weight: 1.0
  text: draw a large circle in the air with the right arm
  category: gesture
  source: anyskill
- id: heldout-013
  weight: 1.0
  text: write a name in the air with one finger
  category: gesture
  source: anyskill
- id: heldout-014
  weight: 1.0
  text: pump a fist in the air three times
  category: gesture
  source: anyskill
- id: heldout-015
  weight: 1.0
  text: give a high five with the right hand
  category: gesture
  source: anyskill
- id: heldout-016
  weight: 1.0
  text: wave away a bad smell
  category: gesture
  source: anyskill
- id: heldout-017
  weight: 1.0
  text: fan the face with one hand because it is hot
  category: gesture
  source: anyskill
- id: heldout-018
  weight: 1.0
  text: flex the biceps like a bodybuilder
  category: gesture
  source: anyskill
- id: heldout-019
  weight: 1.0
  text: mime pulling a rope toward the body
  category: everyday
  source: anyskill
- id: heldout-020
  weight: 1.0
  text: mime being stuck inside a glass box
  category: everyday
  source: anyskill
- id: heldout-021
  weight: 1.0
  text: pretend to lift a very heavy suitcase
  category: everyday
  source: anyskill
- id: heldout-022
  weight: 1.0
  text: pretend to fish with a rod
  category: everyday
  source: anyskill
- id: heldout-023
  weight: 1.0
  text: pretend to paddle a kayak
  category: everyday
  source: anyskill
- id: heldout-024
  weight: 1.0
  text: pretend to ride a horse
  category: everyday
  source: anyskill
- id: heldout-025
  weight: 1.0
  text: pretend to drive a car
  category: everyday
  source: anyskill
- id: heldout-026
  weight: 1.0
  text: play the violin
  category: everyday
  source: anyskill
- id: heldout-027
  weight: 1.0
  text: play the piano
  category: everyday
  source: anyskill
- id: heldout-028
  weight: 1.0
  text: play the trumpet
  category: everyday
  source: anyskill
- id: heldout-029
  weight: 1.0
  text: throw a paper airplane
  category: everyday
  source: anyskill
- id: heldout-030
  weight: 1.0
  text: fly a kite
  category: everyday
  source: anyskill
- id: heldout-031
  weight: 1.0
  text: swat a fly
  category: everyday
  source: anyskill
- id: heldout-032
  weight: 1.0
  text: chop wood with an axe
  category: everyday
  source: anyskill
- id: heldout-033
  weight: 1.0
  text: knead dough on a table
  category: everyday
  source: anyskill
- id: heldout-034
  weight: 1.0
  text: wring out a wet towel
  category: everyday
  source: anyskill
- id: heldout-035
  weight: 1.0
  text: throw confetti in the air
  category: everyday
  source: anyskill
- id: heldout-036
  weight: 1.0
  text: iron clothes
  category: everyday
  source: anyskill
- id: heldout-037
  weight: 1.0
  text: shake out a blanket
  category: everyday
  source: anyskill
- id: heldout-038
  weight: 1.0
  text: open big curtains with both arms
  category: everyday
  source: anyskill
- id: heldout-039
  weight: 1.0
  text: blow out the candles on a cake
  category: everyday
  source: anyskill
- id: heldout-040
  weight: 1.0
  text: open a jar with both hands
  category: everyday
  source: anyskill
- id: heldout-041
  weight: 1.0
  text: put on a backpack
  category: everyday
  source: anyskill
- id: heldout-042
  weight: 1.0
  text: put on socks while standing on one leg
  category: everyday
  source: anyskill
- id: heldout-043
  weight: 1.0
  text: lean on a wall with the right hand
  category: everyday
  source: anyskill
- id: heldout-044
  weight: 1.0
  text: look around on the floor for something lost
  category: everyday
  source: anyskill
- id: heldout-045
  weight: 1.0
  text: reach up to pick an apple from a tree
  category: everyday
  source: anyskill
- id: heldout-046
  weight: 1.0
  text: shiver from the cold, hugging the body
  category: everyday
  source: anyskill
- id: heldout-047
  weight: 1.0
  text: walk on a tightrope with the arms out
  category: locomotion
  source: anyskill
- id: heldout-048
  weight: 1.0
  text: walk through deep snow
  category: locomotion
  source: anyskill
- id: heldout-049
  weight: 1.0
  text: walk against a strong wind
  category: locomotion
  source: anyskill
- id: heldout-050
  weight: 1.0
  text: run in place with high knees
  category: locomotion
  source: anyskill
- id: heldout-051
  weight: 1.0
  text: run backward
  category: locomotion
  source: anyskill
- id: heldout-052
  weight: 1.0
  text: run in a zigzag
  category: locomotion
  source: anyskill
- id: heldout-053
  weight: 1.0
  text: walk in a figure eight
  category: locomotion
  source: anyskill
- id: heldout-054
  weight: 1.0
  text: walk like an old person with a bent back
  category: locomotion
  source: anyskill
- id: heldout-055
  weight: 1.0
  text: walk proudly like a model on a runway
  category: locomotion
  source: anyskill
- id: heldout-056
  weight: 1.0
  text: walk like a robot with stiff legs
  category: locomotion
  source: anyskill
- id: heldout-057
  weight: 1.0
  text: sneak forward like a burglar
  category: locomotion
  source: anyskill
- id: heldout-058
  weight: 1.0
  text: stumble and catch the balance
  category: locomotion
  source: anyskill
- id: heldout-059
  weight: 1.0
  text: slip on ice and wave the arms to stay up
  category: locomotion
  source: anyskill
- id: heldout-060
  weight: 1.0
  text: hop like a kangaroo
  category: locomotion
  source: anyskill
- id: heldout-061
  weight: 1.0
  text: gallop like a horse
  category: locomotion
  source: anyskill
- id: heldout-062
  weight: 1.0
  text: climb over a fence
  category: locomotion
  source: anyskill
- id: heldout-063
  weight: 1.0
  text: jump to touch the ceiling
  category: locomotion
  source: anyskill
- id: heldout-064
  weight: 1.0
  text: play hopscotch
  category: locomotion
  source: anyskill
- id: heldout-065
  weight: 1.0
  text: pretend to be a tree swaying in the wind
  category: pose
  source: anyskill
- id: heldout-066
  weight: 1.0
  text: stretch like a cat on all fours
  category: pose
  source: anyskill
- id: heldout-067
  weight: 1.0
  text: do a bridge pose lying on the back
  category: pose
  source: anyskill
- id: heldout-068
  weight: 1.0
  text: sit on the heels and bow forward to the ground
  category: pose
  source: anyskill
- id: heldout-069
  weight: 1.0
  text: roll the shoulders backward
  category: pose
  source: anyskill
- id: heldout-070
  weight: 1.0
  text: stretch the left arm across the chest
  category: pose
  source: anyskill
- id: heldout-071
  weight: 1.0
  text: get up slowly like an old person
  category: pose
  source: anyskill
- id: heldout-072
  weight: 1.0
  text: pretend to be an elephant swinging its trunk
  category: pose
  source: anyskill
- id: heldout-073
  weight: 1.0
  text: do an Irish jig
  category: dance
  source: anyskill
- id: heldout-074
  weight: 1.0
  text: dance a tango step forward
  category: dance
  source: anyskill
- id: heldout-075
  weight: 1.0
  text: do a flamenco pose with the arms curved above the head
  category: dance
  source: anyskill
- id: heldout-076
  weight: 1.0
  text: hula hoop with the hips
  category: dance
  source: anyskill
- id: heldout-077
  weight: 1.0
  text: do the limbo under a low bar
  category: dance
  source: anyskill
- id: heldout-078
  weight: 1.0
  text: jump rope
  category: sports
  source: anyskill
- id: heldout-079
  weight: 1.0
  text: do a side lunge
  category: sports
  source: anyskill
- id: heldout-080
  weight: 1.0
  text: do a burpee
  category: sports
  source: anyskill
- id: heldout-081
  weight: 1.0
  text: do mountain climbers
  category: sports
  source: anyskill
- id: heldout-082
  weight: 1.0
  text: swing the arms in big circles
  category: sports
  source: anyskill
- id: heldout-083
  weight: 1.0
  text: touch the left knee with the right elbow
  category: sports
  source: anyskill
- id: heldout-084
  weight: 1.0
  text: shoot a hockey puck with a stick
  category: sports
  source: anyskill
- id: heldout-085
  weight: 1.0
  text: dive into a pool
  category: sports
  source: anyskill
- id: heldout-086
  weight: 1.0
  text: throw a shot put
  category: sports
  source: anyskill
- id: heldout-087
  weight: 1.0
  text: surf on a board with the knees bent
  category: sports
  source: anyskill
- id: heldout-088
  weight: 1.0
  text: throw a snowball
  category: sports
  source: anyskill
- id: heldout-089
  weight: 1.0
  text: slide on the knees to celebrate a goal
  category: sports
  source: anyskill
- id: heldout-090
  weight: 1.0
  text: do a pull-up on a bar
  category: sports
  source: anyskill
- id: heldout-091
  weight: 1.0
  text: throw a dart
  category: sports
  source: anyskill
- id: heldout-092
  weight: 1.0
  text: do a sumo stomp
  category: martial_arts
  source: anyskill
- id: heldout-093
  weight: 1.0
  text: pull a rope in a tug of war
  category: object_interaction
  source: anyskill
- id: heldout-094
  weight: 1.0
  text: push a broken-down car
  category: object_interaction
  source: anyskill
- id: heldout-095
  weight: 1.0
  text: wave a flag with both hands
  category: object_interaction
  source: anyskill
- id: heldout-096
  weight: 1.0
  text: carry a baby in both arms
  category: object_interaction
  source: anyskill
- id: heldout-097
  weight: 1.0
  text: pick up a coin from the floor with the left hand
  category: object_interaction
  source: anyskill
- id: heldout-098
  weight: 1.0
  text: do the worm on the floor
  category: dance
  source: anyskill
- id: heldout-099
  weight: 1.0
  text: spin a basketball on one finger
  category: sports
  source: anyskill
- id: heldout-100
  weight: 1.0
  text: pretend to be a scarecrow
  category: pose
  source: anyskill
