format: anyskill-prompts
version: 1
name: eval
description: 'Held-out instructions for benchmarking, none of them in the training sets; the first five are the ones the AnySkill paper evaluates, verbatim. Texts are kept as written: enhance them with `anyskill prompts enhance` to compare backends.'
texts:
- id: eval-001
  weight: 1.0
  text: dance and turn around
  source: anyskill-paper
- id: eval-002
  weight: 1.0
  text: sit down, bent torso, legs folded at knees
  source: anyskill-paper
- id: eval-003
  weight: 1.0
  text: coiling the arm, throw a ball
  source: anyskill-paper
- id: eval-004
  weight: 1.0
  text: legs off the ground, wave hands
  source: anyskill-paper
- id: eval-005
  weight: 1.0
  text: raise two arms
  source: anyskill-paper
- id: eval-006
  weight: 1.0
  text: do a backflip
  source: anyskill
- id: eval-007
  weight: 1.0
  text: pretend to be an airplane
  source: anyskill
- id: eval-008
  weight: 1.0
  text: conduct an orchestra
  source: anyskill
- id: eval-009
  weight: 1.0
  text: walk like a penguin
  source: anyskill
- id: eval-010
  weight: 1.0
  text: do a jumping jack and then bow
  source: anyskill
- id: eval-011
  weight: 1.0
  text: play the drums
  source: anyskill
- id: eval-012
  weight: 1.0
  text: lift the right knee to the chest
  source: anyskill
- id: eval-013
  weight: 1.0
  text: spin around with the arms out
  source: anyskill
- id: eval-014
  weight: 1.0
  text: kick the left leg backward
  source: anyskill
- id: eval-015
  weight: 1.0
  text: crouch down and jump up high
  source: anyskill
- id: eval-016
  weight: 1.0
  text: clap both hands behind the back
  source: anyskill
- id: eval-017
  weight: 1.0
  text: stand on the left leg and raise the right arm
  source: anyskill
- id: eval-018
  weight: 1.0
  text: pretend to swim
  source: anyskill
- id: eval-019
  weight: 1.0
  text: row with both arms
  source: anyskill
- id: eval-020
  weight: 1.0
  text: climb a rope
  source: anyskill
- id: eval-021
  weight: 1.0
  text: walk sideways like a crab
  source: anyskill
- id: eval-022
  weight: 1.0
  text: play the guitar
  source: anyskill
- id: eval-023
  weight: 1.0
  text: do a forward roll
  source: anyskill
- id: eval-024
  weight: 1.0
  text: push a heavy door open
  source: anyskill
- id: eval-025
  weight: 1.0
  text: throw a ball underhand
  source: anyskill
