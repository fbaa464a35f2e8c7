format: anyskill-prompts
version: 1
name: martial_arts
description: Punches, kicks, blocks, stances and falls.
texts:
- id: martial-001
  weight: 1.0
  text: punch the right fist straight forward at shoulder height, emphasizing the punch
  original: punch
  enhanced: punch the right fist straight forward at shoulder height, emphasizing the punch
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-002
  weight: 1.0
  text: punch the left fist straight forward at shoulder height, emphasizing the punch
  original: punch with the left fist
  enhanced: punch the left fist straight forward at shoulder height, emphasizing the punch
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-003
  weight: 1.0
  text: punch the left fist straight forward, then the right fist, both fists guarding the chin, emphasizing the punches
  original: throw a jab and a cross
  enhanced: punch the left fist straight forward, then the right fist, both fists guarding the chin, emphasizing the punches
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-004
  weight: 1.0
  text: punch the right fist upward from the waist to chin height, elbow bent, emphasizing the rising punch
  original: do an uppercut
  enhanced: punch the right fist upward from the waist to chin height, elbow bent, emphasizing the rising punch
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-005
  weight: 1.0
  text: kick the right leg forward up to waist height, emphasizing the kick
  original: kick
  enhanced: kick the right leg forward up to waist height, emphasizing the kick
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-006
  weight: 1.0
  text: lift the right knee and kick the right foot straight forward to waist height, emphasizing the front kick
  original: do a front kick
  enhanced: lift the right knee and kick the right foot straight forward to waist height, emphasizing the front kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-007
  weight: 1.0
  text: lean the torso left and kick the right leg straight out to the side at hip height, emphasizing the side kick
  original: do a side kick
  enhanced: lean the torso left and kick the right leg straight out to the side at hip height, emphasizing the side kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-008
  weight: 1.0
  text: pivot on the left foot and swing the right leg around in an arc to waist height, emphasizing the roundhouse kick
  original: do a roundhouse kick
  enhanced: pivot on the left foot and swing the right leg around in an arc to waist height, emphasizing the roundhouse kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-009
  weight: 1.0
  text: spin around on the left foot and swing the right leg out in a wide arc, emphasizing the spinning kick
  original: do a spinning kick
  enhanced: spin around on the left foot and swing the right leg out in a wide arc, emphasizing the spinning kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-010
  weight: 1.0
  text: pull both hands down and drive the right knee up to the chest, emphasizing the knee strike
  original: do a knee strike
  enhanced: pull both hands down and drive the right knee up to the chest, emphasizing the knee strike
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-011
  weight: 1.0
  text: raise the right forearm up in front of the face to block, left fist at the chin, emphasizing the block
  original: block a punch
  enhanced: raise the right forearm up in front of the face to block, left fist at the chin, emphasizing the block
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-012
  weight: 1.0
  text: dodge down to the left with the head and shoulders lowered, emphasizing the quick dodge
  original: dodge
  enhanced: dodge down to the left with the head and shoulders lowered, emphasizing the quick dodge
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-013
  weight: 1.0
  text: duck down to the left with the head and shoulders lowered, emphasizing the quick dodge
  original: duck
  enhanced: duck down to the left with the head and shoulders lowered, emphasizing the quick dodge
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-014
  weight: 1.0
  text: punch forward with the left fist then the right fist, both fists guarding the chin, emphasizing the punches
  original: box
  enhanced: punch forward with the left fist then the right fist, both fists guarding the chin, emphasizing the punches
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-015
  weight: 1.0
  text: raise both fists in front of the face, punching forward with the right fist, emphasizing the punch
  original: fight
  enhanced: raise both fists in front of the face, punching forward with the right fist, emphasizing the punch
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-016
  weight: 1.0
  text: punch the right fist straight forward from a wide stance, the left fist pulled back to the hip, emphasizing the punch
  original: do karate
  enhanced: punch the right fist straight forward from a wide stance, the left fist pulled back to the hip, emphasizing the punch
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-017
  weight: 1.0
  text: sink into a low wide stance and push the right palm straight forward, left fist at the hip, emphasizing the palm strike
  original: do kung fu
  enhanced: sink into a low wide stance and push the right palm straight forward, left fist at the hip, emphasizing the palm strike
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-018
  weight: 1.0
  text: shift the weight onto the right leg while both arms sweep slowly in front of the chest, emphasizing the slow sweeping arms
  original: practice tai chi
  enhanced: shift the weight onto the right leg while both arms sweep slowly in front of the chest, emphasizing the slow sweeping arms
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-019
  weight: 1.0
  text: raise both hands above the right shoulder and swing them down diagonally to the left hip, emphasizing the sword swing
  original: swing a sword
  enhanced: raise both hands above the right shoulder and swing them down diagonally to the left hip, emphasizing the sword swing
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-020
  weight: 1.0
  text: hold both hands at the waist and thrust them straight forward together, emphasizing the thrusting arms
  original: thrust a spear forward
  enhanced: hold both hands at the waist and thrust them straight forward together, emphasizing the thrusting arms
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-021
  weight: 1.0
  text: step the right foot forward and extend the right arm straight out in front, left arm raised behind, emphasizing the lunge
  original: fence with a sword
  enhanced: step the right foot forward and extend the right arm straight out in front, left arm raised behind, emphasizing the lunge
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-022
  weight: 1.0
  text: bow forward from the waist before a fight, lowering the head, emphasizing the deep bow
  original: bow before a fight
  enhanced: bow forward from the waist before a fight, lowering the head, emphasizing the deep bow
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-023
  weight: 1.0
  text: stand with the left foot forward, knees bent and both fists raised in front of the chin, emphasizing the guard
  original: take a fighting stance
  enhanced: stand with the left foot forward, knees bent and both fists raised in front of the chin, emphasizing the guard
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-024
  weight: 1.0
  text: raise the right hand beside the head and chop it down and forward with the palm edge, emphasizing the chopping hand
  original: do a karate chop
  enhanced: raise the right hand beside the head and chop it down and forward with the palm edge, emphasizing the chopping hand
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-025
  weight: 1.0
  text: swing the right elbow forward and across at chest height, right fist by the chest, emphasizing the elbow strike
  original: elbow strike
  enhanced: swing the right elbow forward and across at chest height, right fist by the chest, emphasizing the elbow strike
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-026
  weight: 1.0
  text: swing the right fist around in a horizontal arc at head height, elbow bent, emphasizing the hook
  original: throw a hook punch
  enhanced: swing the right fist around in a horizontal arc at head height, elbow bent, emphasizing the hook
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-027
  weight: 1.0
  text: lean forward and kick the right leg straight back behind the body, emphasizing the back kick
  original: do a back kick
  enhanced: lean forward and kick the right leg straight back behind the body, emphasizing the back kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-028
  weight: 1.0
  text: jump straight up off the ground with both feet and kick the right leg forward up to waist height, emphasizing the kick
  original: jump and kick
  enhanced: jump straight up off the ground with both feet and kick the right leg forward up to waist height, emphasizing the kick
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-029
  weight: 1.0
  text: swing the straight right leg up high, then bring the heel down hard in front, emphasizing the axe kick
  original: do an axe kick
  enhanced: swing the straight right leg up high, then bring the heel down hard in front, emphasizing the axe kick
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-030
  weight: 1.0
  text: sweep the right forearm across the body from right to left at chest height, emphasizing the parry
  original: parry with the right arm
  enhanced: sweep the right forearm across the body from right to left at chest height, emphasizing the parry
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-031
  weight: 1.0
  text: bounce on both feet and punch the air with the left and right fists in turn, emphasizing the punches
  original: shadow box
  enhanced: bounce on both feet and punch the air with the left and right fists in turn, emphasizing the punches
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-032
  weight: 1.0
  text: crouch low and swing the right leg in a circle along the ground, emphasizing the sweeping leg
  original: sweep the leg
  enhanced: crouch low and swing the right leg in a circle along the ground, emphasizing the sweeping leg
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-033
  weight: 1.0
  text: crouch, tuck the head and roll forward over the back, emphasizing the forward roll
  original: roll forward
  enhanced: crouch, tuck the head and roll forward over the back, emphasizing the forward roll
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-034
  weight: 1.0
  text: fall backward with both arms flung out, emphasizing the fall
  original: fall backward
  enhanced: fall backward with both arms flung out, emphasizing the fall
  category: martial_arts
  source: anyskill
  method: rules
  model: rules-v1
- id: martial-035
  weight: 1.0
  text: push up from the ground with both hands, bring the feet under the body and stand up, emphasizing the rising body
  original: get up from the ground
  enhanced: push up from the ground with both hands, bring the feet under the body and stand up, emphasizing the rising body
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-036
  weight: 1.0
  text: stand on the left leg with the right knee raised high and both arms spread up like wings, emphasizing the raised knee
  original: do a crane stance
  enhanced: stand on the left leg with the right knee raised high and both arms spread up like wings, emphasizing the raised knee
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-037
  weight: 1.0
  text: lift the right foot high and stomp it down hard on the ground, emphasizing the stomping foot
  original: stomp the foot
  enhanced: lift the right foot high and stomp it down hard on the ground, emphasizing the stomping foot
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-038
  weight: 1.0
  text: punch the right fist straight forward three times at shoulder height, emphasizing the punches
  original: punch the air three times
  enhanced: punch the right fist straight forward three times at shoulder height, emphasizing the punches
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-039
  weight: 1.0
  text: crouch low with the knees bent and both arms reaching forward to grab, emphasizing the grabbing arms
  original: wrestle
  enhanced: crouch low with the knees bent and both arms reaching forward to grab, emphasizing the grabbing arms
  category: martial_arts
  source: anyskill
  method: manual
- id: martial-040
  weight: 1.0
  text: push both hands straight forward at chest height with the arms fully extending, emphasizing the push
  original: push an opponent away
  enhanced: push both hands straight forward at chest height with the arms fully extending, emphasizing the push
  category: martial_arts
  source: anyskill
  method: manual
