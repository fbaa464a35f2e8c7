format: anyskill-prompts
version: 1
name: sports
description: Ball games, athletics, gym exercises.
texts:
- id: sports-001
  weight: 1.0
  text: jump up from both feet, pushing both arms overhead to shoot a ball, emphasizing the shot
  original: play basketball
  enhanced: jump up from both feet, pushing both arms overhead to shoot a ball, emphasizing the shot
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-002
  weight: 1.0
  text: bend the knees, then jump and push both arms up over the head to shoot a ball, emphasizing the shooting arms
  original: shoot a basketball
  enhanced: bend the knees, then jump and push both arms up over the head to shoot a ball, emphasizing the shooting arms
  category: sports
  source: anyskill
  method: manual
- id: sports-003
  weight: 1.0
  text: bounce a ball on the ground with the right hand while bending the knees slightly, emphasizing the dribbling hand
  original: dribble a basketball
  enhanced: bounce a ball on the ground with the right hand while bending the knees slightly, emphasizing the dribbling hand
  category: sports
  source: anyskill
  method: manual
- id: sports-004
  weight: 1.0
  text: swing the right leg forward to kick a ball on the ground, emphasizing the kick
  original: play soccer
  enhanced: swing the right leg forward to kick a ball on the ground, emphasizing the kick
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-005
  weight: 1.0
  text: swing the right leg back, then forward to kick a ball on the ground, emphasizing the kick
  original: kick a soccer ball
  enhanced: swing the right leg back, then forward to kick a ball on the ground, emphasizing the kick
  category: sports
  source: anyskill
  method: manual
- id: sports-006
  weight: 1.0
  text: swing the right arm across the body from back to front at waist height, emphasizing the forehand swing
  original: play tennis
  enhanced: swing the right arm across the body from back to front at waist height, emphasizing the forehand swing
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-007
  weight: 1.0
  text: swing the right arm from behind the body forward across the chest at waist height, emphasizing the forehand swing
  original: swing a tennis racket
  enhanced: swing the right arm from behind the body forward across the chest at waist height, emphasizing the forehand swing
  category: sports
  source: anyskill
  method: manual
- id: sports-008
  weight: 1.0
  text: swing both arms from over the right shoulder down and through to the left, hands together, emphasizing the golf swing
  original: play golf
  enhanced: swing both arms from over the right shoulder down and through to the left, hands together, emphasizing the golf swing
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-009
  weight: 1.0
  text: swing both arms together from over the right shoulder down and through to the left, emphasizing the golf swing
  original: swing a golf club
  enhanced: swing both arms together from over the right shoulder down and through to the left, emphasizing the golf swing
  category: sports
  source: anyskill
  method: manual
- id: sports-010
  weight: 1.0
  text: swing both arms level from the right shoulder across the chest as if batting, emphasizing the batting swing
  original: play baseball
  enhanced: swing both arms level from the right shoulder across the chest as if batting, emphasizing the batting swing
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-011
  weight: 1.0
  text: hold both hands together at the right shoulder and swing them level across the chest, emphasizing the batting swing
  original: swing a baseball bat
  enhanced: hold both hands together at the right shoulder and swing them level across the chest, emphasizing the batting swing
  category: sports
  source: anyskill
  method: manual
- id: sports-012
  weight: 1.0
  text: lift the left knee, then throw the right arm forward overhand from behind the head, emphasizing the throwing arm
  original: pitch a baseball
  enhanced: lift the left knee, then throw the right arm forward overhand from behind the head, emphasizing the throwing arm
  category: sports
  source: anyskill
  method: manual
- id: sports-013
  weight: 1.0
  text: throw a ball forward overhand with the right arm, emphasizing the throwing arm
  original: throw a ball
  enhanced: throw a ball forward overhand with the right arm, emphasizing the throwing arm
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-014
  weight: 1.0
  text: reach both hands forward at chest height with palms open to catch a ball, emphasizing the catching hands
  original: catch a ball
  enhanced: reach both hands forward at chest height with palms open to catch a ball, emphasizing the catching hands
  category: sports
  source: anyskill
  method: manual
- id: sports-015
  weight: 1.0
  text: throw a frisbee forward overhand with the right arm, emphasizing the throwing arm
  original: throw a frisbee
  enhanced: throw a frisbee forward overhand with the right arm, emphasizing the throwing arm
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-016
  weight: 1.0
  text: lean the torso forward and sweep both arms in big alternating strokes overhead, emphasizing the swimming strokes
  original: swim
  enhanced: lean the torso forward and sweep both arms in big alternating strokes overhead, emphasizing the swimming strokes
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-017
  weight: 1.0
  text: lean forward and push both hands straight ahead, then sweep them out to the sides and back, emphasizing the sweeping arms
  original: do the breaststroke
  enhanced: lean forward and push both hands straight ahead, then sweep them out to the sides and back, emphasizing the sweeping arms
  category: sports
  source: anyskill
  method: manual
- id: sports-018
  weight: 1.0
  text: jump the feet apart and back together while swinging both arms up overhead, emphasizing the arms meeting overhead
  original: do jumping jacks
  enhanced: jump the feet apart and back together while swinging both arms up overhead, emphasizing the arms meeting overhead
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-019
  weight: 1.0
  text: lie face down, pushing the body up with both arms and the legs straight, emphasizing the straightening arms
  original: do push-ups
  enhanced: lie face down, pushing the body up with both arms and the legs straight, emphasizing the straightening arms
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-020
  weight: 1.0
  text: lie on the back with knees bent, curling the torso up toward the knees, emphasizing the curling torso
  original: do sit-ups
  enhanced: lie on the back with knees bent, curling the torso up toward the knees, emphasizing the curling torso
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-021
  weight: 1.0
  text: squat down until the thighs are level with the ground, both arms held out in front, emphasizing the deep squat
  original: do squats
  enhanced: squat down until the thighs are level with the ground, both arms held out in front, emphasizing the deep squat
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-022
  weight: 1.0
  text: step the right foot forward, bending both knees until the back knee nearly touches the ground, emphasizing the deep lunge
  original: do lunges
  enhanced: step the right foot forward, bending both knees until the back knee nearly touches the ground, emphasizing the deep lunge
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-023
  weight: 1.0
  text: lift both fists from the shoulders straight up above the head, elbows locking, emphasizing the raised arms
  original: lift weights
  enhanced: lift both fists from the shoulders straight up above the head, elbows locking, emphasizing the raised arms
  category: sports
  source: anyskill
  method: manual
- id: sports-024
  weight: 1.0
  text: press both hands from the shoulders straight up above the head, feet apart, emphasizing the raised arms
  original: lift a barbell overhead
  enhanced: press both hands from the shoulders straight up above the head, feet apart, emphasizing the raised arms
  category: sports
  source: anyskill
  method: manual
- id: sports-025
  weight: 1.0
  text: bend the right elbow to lift the right fist from the thigh up to the shoulder, emphasizing the curling arm
  original: do a bicep curl
  enhanced: bend the right elbow to lift the right fist from the thigh up to the shoulder, emphasizing the curling arm
  category: sports
  source: anyskill
  method: manual
- id: sports-026
  weight: 1.0
  text: glide forward by pushing each leg out to the side in turn, torso leaning forward, arms swinging, emphasizing the gliding legs
  original: skate
  enhanced: glide forward by pushing each leg out to the side in turn, torso leaning forward, arms swinging, emphasizing the gliding legs
  category: sports
  source: anyskill
  method: manual
- id: sports-027
  weight: 1.0
  text: bend the knees and lean forward with both arms out in front holding poles, emphasizing the bent knees
  original: ski
  enhanced: bend the knees and lean forward with both arms out in front holding poles, emphasizing the bent knees
  category: sports
  source: anyskill
  method: manual
- id: sports-028
  weight: 1.0
  text: sit with both hands forward on handlebars and pedal the legs in circles, emphasizing the pedaling legs
  original: ride a bicycle
  enhanced: sit with both hands forward on handlebars and pedal the legs in circles, emphasizing the pedaling legs
  category: sports
  source: anyskill
  method: manual
- id: sports-029
  weight: 1.0
  text: lean forward with both arms out, then pull both hands back to the chest while leaning back, emphasizing the rowing pull
  original: row a boat
  enhanced: lean forward with both arms out, then pull both hands back to the chest while leaning back, emphasizing the rowing pull
  category: sports
  source: anyskill
  method: manual
- id: sports-030
  weight: 1.0
  text: toss a ball up with the left hand and hit it with the right palm above the head, emphasizing the serving arm
  original: serve a volleyball
  enhanced: toss a ball up with the left hand and hit it with the right palm above the head, emphasizing the serving arm
  category: sports
  source: anyskill
  method: manual
- id: sports-031
  weight: 1.0
  text: jump up and swing the right arm down hard from above the head, emphasizing the spiking arm
  original: spike a volleyball
  enhanced: jump up and swing the right arm down hard from above the head, emphasizing the spiking arm
  category: sports
  source: anyskill
  method: manual
- id: sports-032
  weight: 1.0
  text: step forward and swing the right arm back then forward low to the ground, emphasizing the underhand swing
  original: bowl a bowling ball
  enhanced: step forward and swing the right arm back then forward low to the ground, emphasizing the underhand swing
  category: sports
  source: anyskill
  method: manual
- id: sports-033
  weight: 1.0
  text: hold the left arm straight out to the side and pull the right hand back to the chin, emphasizing the drawn bow
  original: shoot an arrow with a bow
  enhanced: hold the left arm straight out to the side and pull the right hand back to the chin, emphasizing the drawn bow
  category: sports
  source: anyskill
  method: manual
- id: sports-034
  weight: 1.0
  text: throw a javelin forward overhand with the right arm, emphasizing the throwing arm
  original: throw a javelin
  enhanced: throw a javelin forward overhand with the right arm, emphasizing the throwing arm
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-035
  weight: 1.0
  text: run forward and jump far ahead off the right foot, swinging both arms forward, emphasizing the long jump
  original: do a long jump
  enhanced: run forward and jump far ahead off the right foot, swinging both arms forward, emphasizing the long jump
  category: sports
  source: anyskill
  method: manual
- id: sports-036
  weight: 1.0
  text: run forward and jump up high off the left foot, lifting both knees and arms, emphasizing the high jump
  original: do a high jump
  enhanced: run forward and jump up high off the left foot, lifting both knees and arms, emphasizing the high jump
  category: sports
  source: anyskill
  method: manual
- id: sports-037
  weight: 1.0
  text: rotate both arms in big circles forward at the shoulders, emphasizing the circling arms
  original: warm up
  enhanced: rotate both arms in big circles forward at the shoulders, emphasizing the circling arms
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-038
  weight: 1.0
  text: do jumping jacks, swinging both arms overhead as the feet jump apart and together, emphasizing the jumping jacks
  original: exercise
  enhanced: do jumping jacks, swinging both arms overhead as the feet jump apart and together, emphasizing the jumping jacks
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
- id: sports-039
  weight: 1.0
  text: sit on the ground with both legs straight in front and reach both hands to the toes, emphasizing the stretched legs
  original: stretch the legs
  enhanced: sit on the ground with both legs straight in front and reach both hands to the toes, emphasizing the stretched legs
  category: sports
  source: anyskill
  method: manual
- id: sports-040
  weight: 1.0
  text: put both hands on the ground to the left, swinging both legs over the head, emphasizing the legs passing overhead
  original: do a cartwheel
  enhanced: put both hands on the ground to the left, swinging both legs over the head, emphasizing the legs passing overhead
  category: sports
  source: anyskill
  method: rules
  model: rules-v1
