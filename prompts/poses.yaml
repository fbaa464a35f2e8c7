format: anyskill-prompts
version: 1
name: poses
description: 'Held postures: standing, sitting, kneeling, lying, balancing, yoga.'
texts:
- id: pose-001
  weight: 1.0
  text: stand on the left leg with the right knee lifted to hip height, emphasizing the balance on one leg
  original: stand on one leg
  enhanced: stand on the left leg with the right knee lifted to hip height, emphasizing the balance on one leg
  category: pose
  source: anyskill
  method: manual
- id: pose-002
  weight: 1.0
  text: stand upright and still with both arms relaxed at the sides, emphasizing the upright stance
  original: stand still
  enhanced: stand upright and still with both arms relaxed at the sides, emphasizing the upright stance
  category: pose
  source: anyskill
  method: manual
- id: pose-003
  weight: 1.0
  text: stand up straight with both arms at the sides, emphasizing the upright stance
  original: stand up straight
  enhanced: stand up straight with both arms at the sides, emphasizing the upright stance
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-004
  weight: 1.0
  text: sit down with the knees bent at a right angle, emphasizing the seated pose
  original: sit down
  enhanced: sit down with the knees bent at a right angle, emphasizing the seated pose
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-005
  weight: 1.0
  text: sit on the floor with both legs crossed and both hands resting on the knees, emphasizing the crossed legs
  original: sit cross-legged
  enhanced: sit on the floor with both legs crossed and both hands resting on the knees, emphasizing the crossed legs
  category: pose
  source: anyskill
  method: manual
- id: pose-006
  weight: 1.0
  text: kneel down on both knees with the torso upright and hands on the thighs, emphasizing the kneeling pose
  original: kneel
  enhanced: kneel down on both knees with the torso upright and hands on the thighs, emphasizing the kneeling pose
  category: pose
  source: anyskill
  method: manual
- id: pose-007
  weight: 1.0
  text: kneel down on the right knee, emphasizing the kneeling pose
  original: kneel on one knee
  enhanced: kneel down on the right knee, emphasizing the kneeling pose
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-008
  weight: 1.0
  text: squat down low with the knees deeply bent, emphasizing the deep squat
  original: squat
  enhanced: squat down low with the knees deeply bent, emphasizing the deep squat
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-009
  weight: 1.0
  text: lie down flat on the back on the ground with the arms at the sides, emphasizing the body lying flat
  original: lie down
  enhanced: lie down flat on the back on the ground with the arms at the sides, emphasizing the body lying flat
  category: pose
  source: anyskill
  method: manual
- id: pose-010
  weight: 1.0
  text: lie flat on the back with both arms at the sides and legs straight, emphasizing the body lying flat
  original: lie on the back
  enhanced: lie flat on the back with both arms at the sides and legs straight, emphasizing the body lying flat
  category: pose
  source: anyskill
  method: manual
- id: pose-011
  weight: 1.0
  text: crouch down low with the knees deeply bent, emphasizing the deep squat
  original: crouch
  enhanced: crouch down low with the knees deeply bent, emphasizing the deep squat
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-012
  weight: 1.0
  text: lean the torso forward from the hips with both arms hanging down, emphasizing the forward lean
  original: lean forward
  enhanced: lean the torso forward from the hips with both arms hanging down, emphasizing the forward lean
  category: pose
  source: anyskill
  method: manual
- id: pose-013
  weight: 1.0
  text: lean the torso back from the hips with both arms out to the sides for balance, emphasizing the backward lean
  original: lean back
  enhanced: lean the torso back from the hips with both arms out to the sides for balance, emphasizing the backward lean
  category: pose
  source: anyskill
  method: manual
- id: pose-014
  weight: 1.0
  text: bend forward at the waist until the torso is level with the ground, both arms hanging down, emphasizing the bent torso
  original: bend over
  enhanced: bend forward at the waist until the torso is level with the ground, both arms hanging down, emphasizing the bent torso
  category: pose
  source: anyskill
  method: manual
- id: pose-015
  weight: 1.0
  text: bend the torso to the left, emphasizing the bent torso
  original: bend to the left
  enhanced: bend the torso to the left, emphasizing the bent torso
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-016
  weight: 1.0
  text: stand on the left leg with the right foot pressed to the inner left thigh and both palms joined above the head, emphasizing the balanced tree pose
  original: do yoga
  enhanced: stand on the left leg with the right foot pressed to the inner left thigh and both palms joined above the head, emphasizing the balanced tree pose
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-017
  weight: 1.0
  text: stand on the right leg with the left foot pressed to the inner right knee and both palms together at the chest, emphasizing the balanced tree pose
  original: do a tree pose
  enhanced: stand on the right leg with the left foot pressed to the inner right knee and both palms together at the chest, emphasizing the balanced tree pose
  category: pose
  source: anyskill
  method: manual
- id: pose-018
  weight: 1.0
  text: step the feet wide apart with the front knee bent and stretch both arms out level to the sides, emphasizing the stretched arms
  original: do a warrior pose
  enhanced: step the feet wide apart with the front knee bent and stretch both arms out level to the sides, emphasizing the stretched arms
  category: pose
  source: anyskill
  method: manual
- id: pose-019
  weight: 1.0
  text: stand tall with the feet apart, both fists on the hips and the chest pushed out, emphasizing the fists on the hips
  original: strike a superhero pose
  enhanced: stand tall with the feet apart, both fists on the hips and the chest pushed out, emphasizing the fists on the hips
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-020
  weight: 1.0
  text: freeze with the right arm raised above the head and the left hand on the hip, emphasizing the still pose
  original: pose like a statue
  enhanced: freeze with the right arm raised above the head and the left hand on the hip, emphasizing the still pose
  category: pose
  source: anyskill
  method: manual
- id: pose-021
  weight: 1.0
  text: balance on the right leg with the left leg lifted behind and both arms out to the sides, emphasizing the balance on one leg
  original: balance on the right leg
  enhanced: balance on the right leg with the left leg lifted behind and both arms out to the sides, emphasizing the balance on one leg
  category: pose
  source: anyskill
  method: manual
- id: pose-022
  weight: 1.0
  text: hold the body straight and level, resting on both forearms and the toes, emphasizing the straight body
  original: hold a plank
  enhanced: hold the body straight and level, resting on both forearms and the toes, emphasizing the straight body
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-023
  weight: 1.0
  text: place both hands on the ground, kicking both legs straight up overhead, emphasizing the legs straight up
  original: do a handstand
  enhanced: place both hands on the ground, kicking both legs straight up overhead, emphasizing the legs straight up
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-024
  weight: 1.0
  text: sit cross-legged on the floor with the back straight and both hands resting on the knees, emphasizing the still seated pose
  original: meditate
  enhanced: sit cross-legged on the floor with the back straight and both hands resting on the knees, emphasizing the still seated pose
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-025
  weight: 1.0
  text: press both palms together in front of the chest with the head bowed, emphasizing the joined palms
  original: pray
  enhanced: press both palms together in front of the chest with the head bowed, emphasizing the joined palms
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-026
  weight: 1.0
  text: hang the head low with shoulders slumped forward and arms limp at the sides, emphasizing the hanging head
  original: look sad
  enhanced: hang the head low with shoulders slumped forward and arms limp at the sides, emphasizing the hanging head
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-027
  weight: 1.0
  text: jump up and down with both arms raised above the head, emphasizing the raised arms
  original: look happy
  enhanced: jump up and down with both arms raised above the head, emphasizing the raised arms
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-028
  weight: 1.0
  text: stamp the right foot, shaking both fists in front of the chest, emphasizing the shaking fists
  original: look angry
  enhanced: stamp the right foot, shaking both fists in front of the chest, emphasizing the shaking fists
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-029
  weight: 1.0
  text: bend forward with both hands on the knees and the head hanging down, emphasizing the hands on the knees
  original: look tired
  enhanced: bend forward with both hands on the knees and the head hanging down, emphasizing the hands on the knees
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-030
  weight: 1.0
  text: lean back, raising both hands in front of the face, emphasizing the hands shielding the face
  original: look scared
  enhanced: lean back, raising both hands in front of the face, emphasizing the hands shielding the face
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-031
  weight: 1.0
  text: stand tall with the chest out and both fists on the hips, emphasizing the fists on the hips
  original: look proud
  enhanced: stand tall with the chest out and both fists on the hips, emphasizing the fists on the hips
  category: pose
  source: anyskill
  method: rules
  model: rules-v1
- id: pose-032
  weight: 1.0
  text: stand with feet wide apart and both arms stretched out to the sides at shoulder height, emphasizing the wide stance
  original: stand with feet apart and arms out to the sides
  enhanced: stand with feet wide apart and both arms stretched out to the sides at shoulder height, emphasizing the wide stance
  category: pose
  source: anyskill
  method: manual
- id: pose-033
  weight: 1.0
  text: lace both hands behind the head with the elbows pointing out to the sides, emphasizing the hands behind the head
  original: put the hands behind the head
  enhanced: lace both hands behind the head with the elbows pointing out to the sides, emphasizing the hands behind the head
  category: pose
  source: anyskill
  method: manual
- id: pose-034
  weight: 1.0
  text: sit on the floor with the knees pulled up to the chest and both arms wrapped around the shins, emphasizing the hugged knees
  original: hug the knees while sitting
  enhanced: sit on the floor with the knees pulled up to the chest and both arms wrapped around the shins, emphasizing the hugged knees
  category: pose
  source: anyskill
  method: manual
- id: pose-035
  weight: 1.0
  text: sit down and rest the chin on the right hand with the right elbow on the knee, emphasizing the hand under the chin
  original: sit and rest the chin on one hand
  enhanced: sit down and rest the chin on the right hand with the right elbow on the knee, emphasizing the hand under the chin
  category: pose
  source: anyskill
  method: manual
- id: pose-036
  weight: 1.0
  text: rise onto the toes with both heels lifted off the ground and arms at the sides, emphasizing the raised heels
  original: stand on tiptoes
  enhanced: rise onto the toes with both heels lifted off the ground and arms at the sides, emphasizing the raised heels
  category: pose
  source: anyskill
  method: manual
- id: pose-037
  weight: 1.0
  text: tilt the head toward the left shoulder with the body upright, emphasizing the tilted head
  original: tilt the head to the side
  enhanced: tilt the head toward the left shoulder with the body upright, emphasizing the tilted head
  category: pose
  source: anyskill
  method: manual
- id: pose-038
  weight: 1.0
  text: arch the back with the chest pushed up and the head tilted back, emphasizing the curved back
  original: arch the back
  enhanced: arch the back with the chest pushed up and the head tilted back, emphasizing the curved back
  category: pose
  source: anyskill
  method: manual
- id: pose-039
  weight: 1.0
  text: twist the torso to the right from the waist with both arms following, hips facing forward, emphasizing the twisted torso
  original: twist the torso to the right
  enhanced: twist the torso to the right from the waist with both arms following, hips facing forward, emphasizing the twisted torso
  category: pose
  source: anyskill
  method: manual
- id: pose-040
  weight: 1.0
  text: stretch both arms straight up overhead and lean the torso to the left, emphasizing the stretched arms
  original: stretch
  enhanced: stretch both arms straight up overhead and lean the torso to the left, emphasizing the stretched arms
  category: pose
  source: anyskill
  method: manual
