format: anyskill-prompts
version: 1
name: gestures
description: 'Hand and arm gestures: waving, pointing, clapping, signs.'
texts:
- id: gesture-001
  weight: 1.0
  text: raise the right hand beside the head, waving it side to side, emphasizing the waving hand
  original: wave hello
  enhanced: raise the right hand beside the head, waving it side to side, emphasizing the waving hand
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-002
  weight: 1.0
  text: raise the left hand beside the head and wave it side to side, emphasizing the waving left hand
  original: wave goodbye with the left hand
  enhanced: raise the left hand beside the head and wave it side to side, emphasizing the waving left hand
  category: gesture
  source: anyskill
  method: manual
- id: gesture-003
  weight: 1.0
  text: raise both arms straight up above the head and hold them there, emphasizing the raised arms
  original: raise both arms and hold them up
  enhanced: raise both arms straight up above the head and hold them there, emphasizing the raised arms
  category: gesture
  source: anyskill
  method: manual
- id: gesture-004
  weight: 1.0
  text: raise the right hand high above the head, emphasizing the raised hand
  original: raise the right hand
  enhanced: raise the right hand high above the head, emphasizing the raised hand
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-005
  weight: 1.0
  text: raise the left arm high above the head, emphasizing the raised arm
  original: raise the left arm
  enhanced: raise the left arm high above the head, emphasizing the raised arm
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-006
  weight: 1.0
  text: clap both hands together in front of the chest, emphasizing the clapping hands
  original: clap hands
  enhanced: clap both hands together in front of the chest, emphasizing the clapping hands
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-007
  weight: 1.0
  text: raise both arms overhead and clap the hands together above the head, emphasizing the clapping hands
  original: clap above the head
  enhanced: raise both arms overhead and clap the hands together above the head, emphasizing the clapping hands
  category: gesture
  source: anyskill
  method: manual
- id: gesture-008
  weight: 1.0
  text: point the right arm straight forward at shoulder height, emphasizing the pointing arm
  original: point forward
  enhanced: point the right arm straight forward at shoulder height, emphasizing the pointing arm
  category: gesture
  source: anyskill
  method: manual
- id: gesture-009
  weight: 1.0
  text: point the right arm to the left, emphasizing the pointing arm
  original: point to the left
  enhanced: point the right arm to the left, emphasizing the pointing arm
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-010
  weight: 1.0
  text: point the right arm straight up at the sky, emphasizing the pointing arm
  original: point up at the sky
  enhanced: point the right arm straight up at the sky, emphasizing the pointing arm
  category: gesture
  source: anyskill
  method: manual
- id: gesture-011
  weight: 1.0
  text: raise the right hand to the forehead with the elbow out to the side, emphasizing the hand at the forehead
  original: salute
  enhanced: raise the right hand to the forehead with the elbow out to the side, emphasizing the hand at the forehead
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-012
  weight: 1.0
  text: lift both shoulders up toward the ears with both palms turned up, emphasizing the raised shoulders
  original: shrug
  enhanced: lift both shoulders up toward the ears with both palms turned up, emphasizing the raised shoulders
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-013
  weight: 1.0
  text: nod the head up and down, emphasizing the nodding head
  original: nod
  enhanced: nod the head up and down, emphasizing the nodding head
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-014
  weight: 1.0
  text: shake the head left and right, emphasizing the shaking head
  original: shake the head
  enhanced: shake the head left and right, emphasizing the shaking head
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-015
  weight: 1.0
  text: hold the right fist out in front of the chest with the thumb pointing up, emphasizing the raised thumb
  original: give a thumbs up
  enhanced: hold the right fist out in front of the chest with the thumb pointing up, emphasizing the raised thumb
  category: gesture
  source: anyskill
  method: manual
- id: gesture-016
  weight: 1.0
  text: touch the fingers of the right hand to the lips, then swing the right arm forward with the palm open, emphasizing the outstretched hand
  original: blow a kiss
  enhanced: touch the fingers of the right hand to the lips, then swing the right arm forward with the palm open, emphasizing the outstretched hand
  category: gesture
  source: anyskill
  method: manual
- id: gesture-017
  weight: 1.0
  text: lift both hands to the face and press the palms over the eyes, emphasizing the hands covering the face
  original: cover the face with both hands
  enhanced: lift both hands to the face and press the palms over the eyes, emphasizing the hands covering the face
  category: gesture
  source: anyskill
  method: manual
- id: gesture-018
  weight: 1.0
  text: stand upright with both hands on the hips and the elbows pointing out to the sides, emphasizing the hands on the hips
  original: put both hands on the hips
  enhanced: stand upright with both hands on the hips and the elbows pointing out to the sides, emphasizing the hands on the hips
  category: gesture
  source: anyskill
  method: manual
- id: gesture-019
  weight: 1.0
  text: cross both arms in front of the chest, emphasizing the crossed arms
  original: cross arms
  enhanced: cross both arms in front of the chest, emphasizing the crossed arms
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-020
  weight: 1.0
  text: raise the right hand to the top of the head and scratch with the fingers, elbow out to the side, emphasizing the hand on the head
  original: scratch the head
  enhanced: raise the right hand to the top of the head and scratch with the fingers, elbow out to the side, emphasizing the hand on the head
  category: gesture
  source: anyskill
  method: manual
- id: gesture-021
  weight: 1.0
  text: raise both arms above the head and wave them side to side, emphasizing the waving arms
  original: wave both arms to get attention
  enhanced: raise both arms above the head and wave them side to side, emphasizing the waving arms
  category: gesture
  source: anyskill
  method: manual
- id: gesture-022
  weight: 1.0
  text: hold the right arm out in front with the palm up and curl the fingers toward the chest, emphasizing the beckoning hand
  original: beckon someone to come closer
  enhanced: hold the right arm out in front with the palm up and curl the fingers toward the chest, emphasizing the beckoning hand
  category: gesture
  source: anyskill
  method: manual
- id: gesture-023
  weight: 1.0
  text: push the right arm straight forward with the palm facing out at shoulder height, emphasizing the open palm
  original: make a stop sign with the right hand
  enhanced: push the right arm straight forward with the palm facing out at shoulder height, emphasizing the open palm
  category: gesture
  source: anyskill
  method: manual
- id: gesture-024
  weight: 1.0
  text: hold both arms straight out in front at shoulder height, palms down, emphasizing the level arms
  original: hold both arms out in front
  enhanced: hold both arms straight out in front at shoulder height, palms down, emphasizing the level arms
  category: gesture
  source: anyskill
  method: manual
- id: gesture-025
  weight: 1.0
  text: spread both arms wide to the sides and flap them up and down, emphasizing the flapping arms
  original: flap arms like a bird
  enhanced: spread both arms wide to the sides and flap them up and down, emphasizing the flapping arms
  category: gesture
  source: anyskill
  method: manual
- id: gesture-026
  weight: 1.0
  text: raise both arms high in a V shape above the head, emphasizing the V of the arms
  original: cheer
  enhanced: raise both arms high in a V shape above the head, emphasizing the V of the arms
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-027
  weight: 1.0
  text: jump straight up with both fists raised high above the head, emphasizing the raised fists
  original: celebrate
  enhanced: jump straight up with both fists raised high above the head, emphasizing the raised fists
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-028
  weight: 1.0
  text: bow forward from the waist, lowering the head, emphasizing the deep bow
  original: bow
  enhanced: bow forward from the waist, lowering the head, emphasizing the deep bow
  category: gesture
  source: anyskill
  method: rules
  model: rules-v1
- id: gesture-029
  weight: 1.0
  text: raise both arms overhead and wave both hands side to side, emphasizing the waving hands
  original: wave both hands overhead
  enhanced: raise both arms overhead and wave both hands side to side, emphasizing the waving hands
  category: gesture
  source: anyskill
  method: manual
- id: gesture-030
  weight: 1.0
  text: raise the right fist straight up above the head, emphasizing the raised fist
  original: raise a fist
  enhanced: raise the right fist straight up above the head, emphasizing the raised fist
  category: gesture
  source: anyskill
  method: manual
- id: gesture-031
  weight: 1.0
  text: bring both hands together in front of the chest and rub the palms back and forth, emphasizing the rubbing hands
  original: rub the hands together
  enhanced: bring both hands together in front of the chest and rub the palms back and forth, emphasizing the rubbing hands
  category: gesture
  source: anyskill
  method: manual
- id: gesture-032
  weight: 1.0
  text: press both palms against the sides of the head with the elbows bent forward, emphasizing the hands on the head
  original: hold the head in both hands
  enhanced: press both palms against the sides of the head with the elbows bent forward, emphasizing the hands on the head
  category: gesture
  source: anyskill
  method: manual
- id: gesture-033
  weight: 1.0
  text: stretch both arms wide out to the sides at shoulder height, emphasizing the outstretched arms
  original: stretch the arms wide
  enhanced: stretch both arms wide out to the sides at shoulder height, emphasizing the outstretched arms
  category: gesture
  source: anyskill
  method: manual
- id: gesture-034
  weight: 1.0
  text: hold the right hand out in front at waist height and shake it up and down, emphasizing the shaking hand
  original: shake the right hand
  enhanced: hold the right hand out in front at waist height and shake it up and down, emphasizing the shaking hand
  category: gesture
  source: anyskill
  method: manual
- id: gesture-035
  weight: 1.0
  text: reach the right hand across the chest and tap the left shoulder with the fingers, emphasizing the tapping hand
  original: tap the shoulder
  enhanced: reach the right hand across the chest and tap the left shoulder with the fingers, emphasizing the tapping hand
  category: gesture
  source: anyskill
  method: manual
- id: gesture-036
  weight: 1.0
  text: bend forward at the waist with straight legs and touch the toes with both hands, emphasizing the reach to the toes
  original: touch the toes
  enhanced: bend forward at the waist with straight legs and touch the toes with both hands, emphasizing the reach to the toes
  category: gesture
  source: anyskill
  method: manual
- id: gesture-037
  weight: 1.0
  text: raise the right hand and touch the tip of the nose with the right index finger, emphasizing the finger on the nose
  original: touch the nose with the right finger
  enhanced: raise the right hand and touch the tip of the nose with the right index finger, emphasizing the finger on the nose
  category: gesture
  source: anyskill
  method: manual
- id: gesture-038
  weight: 1.0
  text: stretch both arms straight up above the head and rise onto the toes, emphasizing the arms reaching up
  original: reach for the sky
  enhanced: stretch both arms straight up above the head and rise onto the toes, emphasizing the arms reaching up
  category: gesture
  source: anyskill
  method: manual
- id: gesture-039
  weight: 1.0
  text: place the right palm flat on the left side of the chest, elbow bent, emphasizing the hand on the chest
  original: put the right hand on the heart
  enhanced: place the right palm flat on the left side of the chest, elbow bent, emphasizing the hand on the chest
  category: gesture
  source: anyskill
  method: manual
- id: gesture-040
  weight: 1.0
  text: raise both arms above the head and curve them so the fingertips touch on top, emphasizing the arms forming a heart
  original: make a heart shape above the head
  enhanced: raise both arms above the head and curve them so the fingertips touch on top, emphasizing the arms forming a heart
  category: gesture
  source: anyskill
  method: manual
