format: anyskill-prompts
version: 1
name: dance
description: Dance moves and styles.
texts:
- id: dance-001
  weight: 1.0
  text: sway the hips side to side, stepping left and right with both arms swinging above the head, emphasizing the dance steps
  original: dance
  enhanced: sway the hips side to side, stepping left and right with both arms swinging above the head, emphasizing the dance steps
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-002
  weight: 1.0
  text: sway the hips side to side with both arms swinging overhead, then spin around to the left in a full circle, emphasizing the spin
  original: dance and spin
  enhanced: sway the hips side to side with both arms swinging overhead, then spin around to the left in a full circle, emphasizing the spin
  category: dance
  source: anyskill
  method: manual
- id: dance-003
  weight: 1.0
  text: hop lightly from foot to foot with both arms swinging high above the head, emphasizing the bouncing steps
  original: dance happily
  enhanced: hop lightly from foot to foot with both arms swinging high above the head, emphasizing the bouncing steps
  category: dance
  source: anyskill
  method: manual
- id: dance-004
  weight: 1.0
  text: move both arms in stiff right angles at the elbows, turning the head in sharp steps, emphasizing the stiff robotic arms
  original: do the robot dance
  enhanced: move both arms in stiff right angles at the elbows, turning the head in sharp steps, emphasizing the stiff robotic arms
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-005
  weight: 1.0
  text: slide the feet backward one at a time, heels lifting, torso upright, emphasizing the backward sliding feet
  original: moonwalk
  enhanced: slide the feet backward one at a time, heels lifting, torso upright, emphasizing the backward sliding feet
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-006
  weight: 1.0
  text: rise onto the toes with both arms curved in a circle above the head, emphasizing the arms curved overhead
  original: do ballet
  enhanced: rise onto the toes with both arms curved in a circle above the head, emphasizing the arms curved overhead
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-007
  weight: 1.0
  text: spin around on the right foot with both arms held out to the sides, emphasizing the twirl
  original: twirl
  enhanced: spin around on the right foot with both arms held out to the sides, emphasizing the twirl
  category: dance
  source: anyskill
  method: manual
- id: dance-008
  weight: 1.0
  text: spin around on the toes of the right foot with the left foot touching the right knee and arms curved in front, emphasizing the pirouette
  original: pirouette on the right foot
  enhanced: spin around on the toes of the right foot with the left foot touching the right knee and arms curved in front, emphasizing the pirouette
  category: dance
  source: anyskill
  method: manual
- id: dance-009
  weight: 1.0
  text: sway the hips side to side, emphasizing the swaying hips
  original: sway side to side
  enhanced: sway the hips side to side, emphasizing the swaying hips
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-010
  weight: 1.0
  text: shake the hips side to side, emphasizing the shaking hips
  original: shake the hips
  enhanced: shake the hips side to side, emphasizing the shaking hips
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-011
  weight: 1.0
  text: point the right arm up diagonally above the head, then down across the body to the left hip, emphasizing the pointing arm
  original: do a disco move pointing up
  enhanced: point the right arm up diagonally above the head, then down across the body to the left hip, emphasizing the pointing arm
  category: dance
  source: anyskill
  method: manual
- id: dance-012
  weight: 1.0
  text: twist the hips and knees left and right with both arms bent at the sides, emphasizing the twisting hips
  original: do the twist
  enhanced: twist the hips and knees left and right with both arms bent at the sides, emphasizing the twisting hips
  category: dance
  source: anyskill
  method: manual
- id: dance-013
  weight: 1.0
  text: step forward and back with quick small steps, swaying the hips, both arms bent at the elbows, emphasizing the quick steps
  original: dance the cha-cha
  enhanced: step forward and back with quick small steps, swaying the hips, both arms bent at the elbows, emphasizing the quick steps
  category: dance
  source: anyskill
  method: manual
- id: dance-014
  weight: 1.0
  text: step the right foot forward and back while swaying the hips, both arms bent at the sides, emphasizing the hip sway
  original: do a salsa step
  enhanced: step the right foot forward and back while swaying the hips, both arms bent at the sides, emphasizing the hip sway
  category: dance
  source: anyskill
  method: manual
- id: dance-015
  weight: 1.0
  text: bounce the knees to the beat, swinging both arms across the chest and stepping side to side, emphasizing the bouncing knees
  original: hip hop dance
  enhanced: bounce the knees to the beat, swinging both arms across the chest and stepping side to side, emphasizing the bouncing knees
  category: dance
  source: anyskill
  method: manual
- id: dance-016
  weight: 1.0
  text: tap the heels and toes of both feet quickly on the floor, arms loose at the sides, emphasizing the tapping feet
  original: tap dance
  enhanced: tap the heels and toes of both feet quickly on the floor, arms loose at the sides, emphasizing the tapping feet
  category: dance
  source: anyskill
  method: manual
- id: dance-017
  weight: 1.0
  text: crouch down with both hands on the floor and kick the legs around in a circle, emphasizing the legs sweeping around
  original: breakdance
  enhanced: crouch down with both hands on the floor and kick the legs around in a circle, emphasizing the legs sweeping around
  category: dance
  source: anyskill
  method: manual
- id: dance-018
  weight: 1.0
  text: step forward, to the side and together in a smooth triangle with both arms held up as if holding a partner, emphasizing the gliding steps
  original: do a waltz step
  enhanced: step forward, to the side and together in a smooth triangle with both arms held up as if holding a partner, emphasizing the gliding steps
  category: dance
  source: anyskill
  method: manual
- id: dance-019
  weight: 1.0
  text: sway the hips side to side with both arms raised straight up in the air, emphasizing the raised arms
  original: dance with both arms in the air
  enhanced: sway the hips side to side with both arms raised straight up in the air, emphasizing the raised arms
  category: dance
  source: anyskill
  method: manual
- id: dance-020
  weight: 1.0
  text: jump straight up off the ground with both feet and clap both hands together in front of the chest to the music, emphasizing the clapping hands
  original: jump and clap to the music
  enhanced: jump straight up off the ground with both feet and clap both hands together in front of the chest to the music, emphasizing the clapping hands
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-021
  weight: 1.0
  text: jump from side to side pumping both fists up above the head, emphasizing the pumping fists
  original: do a victory dance
  enhanced: jump from side to side pumping both fists up above the head, emphasizing the pumping fists
  category: dance
  source: anyskill
  method: manual
- id: dance-022
  weight: 1.0
  text: tuck both hands under the armpits and flap the elbows up and down while bobbing the head, emphasizing the flapping elbows
  original: dance like a chicken
  enhanced: tuck both hands under the armpits and flap the elbows up and down while bobbing the head, emphasizing the flapping elbows
  category: dance
  source: anyskill
  method: manual
- id: dance-023
  weight: 1.0
  text: step to the left with the right foot and clap both hands together in front of the chest, emphasizing the clapping hands
  original: step to the left and clap
  enhanced: step to the left with the right foot and clap both hands together in front of the chest, emphasizing the clapping hands
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-024
  weight: 1.0
  text: swing both straight arms back and forth on opposite sides of the hips, emphasizing the swinging arms
  original: do the floss
  enhanced: swing both straight arms back and forth on opposite sides of the hips, emphasizing the swinging arms
  category: dance
  source: anyskill
  method: manual
- id: dance-025
  weight: 1.0
  text: swing both arms side to side across the body as the hips sway the other way, emphasizing the swinging arms
  original: swing the arms and hips
  enhanced: swing both arms side to side across the body as the hips sway the other way, emphasizing the swinging arms
  category: dance
  source: anyskill
  method: manual
- id: dance-026
  weight: 1.0
  text: shake both shoulders quickly forward and back with the arms bent, emphasizing the shaking shoulders
  original: do a shimmy
  enhanced: shake both shoulders quickly forward and back with the arms bent, emphasizing the shaking shoulders
  category: dance
  source: anyskill
  method: manual
- id: dance-027
  weight: 1.0
  text: bounce up and down to the beat with both knees bending softly, emphasizing the bouncing knees
  original: bounce to the beat
  enhanced: bounce up and down to the beat with both knees bending softly, emphasizing the bouncing knees
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-028
  weight: 1.0
  text: spin around to the left in a full circle on the right foot, emphasizing the full turn
  original: spin on one foot
  enhanced: spin around to the left in a full circle on the right foot, emphasizing the full turn
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-029
  weight: 1.0
  text: kick the right leg straight up to head height with both arms out to the sides, emphasizing the high kick
  original: do a high kick dance move
  enhanced: kick the right leg straight up to head height with both arms out to the sides, emphasizing the high kick
  category: dance
  source: anyskill
  method: manual
- id: dance-030
  weight: 1.0
  text: stretch both arms out in front, then touch the shoulders, the head and the hips in turn, emphasizing the arm moves
  original: dance the macarena
  enhanced: stretch both arms out in front, then touch the shoulders, the head and the hips in turn, emphasizing the arm moves
  category: dance
  source: anyskill
  method: manual
- id: dance-031
  weight: 1.0
  text: raise both arms above the head and sway them slowly side to side, emphasizing the swaying arms
  original: wave arms in the air like at a concert
  enhanced: raise both arms above the head and sway them slowly side to side, emphasizing the swaying arms
  category: dance
  source: anyskill
  method: manual
- id: dance-032
  weight: 1.0
  text: roll the chest, then the belly, then the hips forward in one wave while the knees bend, emphasizing the rolling torso
  original: do a body roll
  enhanced: roll the chest, then the belly, then the hips forward in one wave while the knees bend, emphasizing the rolling torso
  category: dance
  source: anyskill
  method: manual
- id: dance-033
  weight: 1.0
  text: slide to the side with both feet, emphasizing the sideways steps
  original: slide to the side
  enhanced: slide to the side with both feet, emphasizing the sideways steps
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-034
  weight: 1.0
  text: jump straight up and twist the hips to the left in the air, arms tucked in, emphasizing the twist in the air
  original: jump and twist in the air
  enhanced: jump straight up and twist the hips to the left in the air, arms tucked in, emphasizing the twist in the air
  category: dance
  source: anyskill
  method: manual
- id: dance-035
  weight: 1.0
  text: kick the right leg high in front, then the left, with both hands on the hips, emphasizing the high kicks
  original: do the can-can
  enhanced: kick the right leg high in front, then the left, with both hands on the hips, emphasizing the high kicks
  category: dance
  source: anyskill
  method: manual
- id: dance-036
  weight: 1.0
  text: step around in a circle with bouncy steps, swinging both arms above the head, emphasizing the circular steps
  original: dance in a circle
  enhanced: step around in a circle with bouncy steps, swinging both arms above the head, emphasizing the circular steps
  category: dance
  source: anyskill
  method: manual
- id: dance-037
  weight: 1.0
  text: tap the right foot on the ground to the beat, emphasizing the tapping foot
  original: tap the right foot to the beat
  enhanced: tap the right foot on the ground to the beat, emphasizing the tapping foot
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-038
  weight: 1.0
  text: hold both hands up beside the face with the fingers spread wide and shake them, emphasizing the spread fingers
  original: do a jazz hands move
  enhanced: hold both hands up beside the face with the fingers spread wide and shake them, emphasizing the spread fingers
  category: dance
  source: anyskill
  method: manual
- id: dance-039
  weight: 1.0
  text: bow forward from the waist after a dance, lowering the head, emphasizing the deep bow
  original: bow after a dance
  enhanced: bow forward from the waist after a dance, lowering the head, emphasizing the deep bow
  category: dance
  source: anyskill
  method: rules
  model: rules-v1
- id: dance-040
  weight: 1.0
  text: take small quick steps side to side with the knees soft and the arms swinging at the waist, emphasizing the small steps
  original: dance with small steps
  enhanced: take small quick steps side to side with the knees soft and the arms swinging at the waist, emphasizing the small steps
  category: dance
  source: anyskill
  method: manual
