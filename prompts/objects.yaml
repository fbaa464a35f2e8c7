format: anyskill-prompts
version: 1
name: objects
description: Interactions with a ball, a door, a chair and other objects.
texts:
- id: object-001
  weight: 1.0
  text: pick up a ball with both hands, emphasizing the lifting hands
  original: pick up a ball
  enhanced: pick up a ball with both hands, emphasizing the lifting hands
  category: object_interaction
  source: anyskill
  method: rules
  model: rules-v1
- id: object-002
  weight: 1.0
  text: bounce a ball down on the ground in front with the right hand, knees slightly bent, emphasizing the bouncing hand
  original: bounce a ball
  enhanced: bounce a ball down on the ground in front with the right hand, knees slightly bent, emphasizing the bouncing hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-003
  weight: 1.0
  text: bend the knees and swing the right arm forward low along the ground to roll a ball, emphasizing the low swing
  original: roll a ball forward
  enhanced: bend the knees and swing the right arm forward low along the ground to roll a ball, emphasizing the low swing
  category: object_interaction
  source: anyskill
  method: manual
- id: object-004
  weight: 1.0
  text: swing the right leg forward to kick a ball ahead against a wall, emphasizing the kick
  original: kick a ball against a wall
  enhanced: swing the right leg forward to kick a ball ahead against a wall, emphasizing the kick
  category: object_interaction
  source: anyskill
  method: manual
- id: object-005
  weight: 1.0
  text: toss a ball straight up with both hands, then reach both hands up to catch it, emphasizing the catching hands
  original: throw a ball up and catch it
  enhanced: toss a ball straight up with both hands, then reach both hands up to catch it, emphasizing the catching hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-006
  weight: 1.0
  text: hold a ball in both hands straight up above the head, emphasizing the raised arms
  original: hold a ball above the head
  enhanced: hold a ball in both hands straight up above the head, emphasizing the raised arms
  category: object_interaction
  source: anyskill
  method: manual
- id: object-007
  weight: 1.0
  text: toss balls up in turn with both hands held in front of the chest, emphasizing the tossing hands
  original: juggle three balls
  enhanced: toss balls up in turn with both hands held in front of the chest, emphasizing the tossing hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-008
  weight: 1.0
  text: toss a ball from the right hand across to the left hand in front of the chest, emphasizing the tossing hands
  original: toss a ball from hand to hand
  enhanced: toss a ball from the right hand across to the left hand in front of the chest, emphasizing the tossing hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-009
  weight: 1.0
  text: grip a door handle with the right hand and pull it toward the body, emphasizing the hand on the handle
  original: open the door
  enhanced: grip a door handle with the right hand and pull it toward the body, emphasizing the hand on the handle
  category: object_interaction
  source: anyskill
  method: manual
- id: object-010
  weight: 1.0
  text: push the right hand forward at chest height to swing a door shut, emphasizing the pushing hand
  original: close the door
  enhanced: push the right hand forward at chest height to swing a door shut, emphasizing the pushing hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-011
  weight: 1.0
  text: step forward and push both hands straight ahead at chest height to open a door, emphasizing the push
  original: push the door open
  enhanced: step forward and push both hands straight ahead at chest height to open a door, emphasizing the push
  category: object_interaction
  source: anyskill
  method: manual
- id: object-012
  weight: 1.0
  text: grip a handle with the right hand and pull it back toward the body, stepping back, emphasizing the pulling arm
  original: pull the door open
  enhanced: grip a handle with the right hand and pull it back toward the body, stepping back, emphasizing the pulling arm
  category: object_interaction
  source: anyskill
  method: manual
- id: object-013
  weight: 1.0
  text: walk forward through a doorway with the right hand pushing the door aside, emphasizing the walking stride
  original: walk through a door
  enhanced: walk forward through a doorway with the right hand pushing the door aside, emphasizing the walking stride
  category: object_interaction
  source: anyskill
  method: manual
- id: object-014
  weight: 1.0
  text: knock with the right fist at head height, then pull a handle back toward the body, emphasizing the pulling hand
  original: knock and open the door
  enhanced: knock with the right fist at head height, then pull a handle back toward the body, emphasizing the pulling hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-015
  weight: 1.0
  text: hold the right hand out at waist height and twist the wrist to the right, emphasizing the turning wrist
  original: lock the door with a key
  enhanced: hold the right hand out at waist height and twist the wrist to the right, emphasizing the turning wrist
  category: object_interaction
  source: anyskill
  method: manual
- id: object-016
  weight: 1.0
  text: sit down on a chair with the knees bent at a right angle, emphasizing the seated pose
  original: sit on a chair
  enhanced: sit down on a chair with the knees bent at a right angle, emphasizing the seated pose
  category: object_interaction
  source: anyskill
  method: rules
  model: rules-v1
- id: object-017
  weight: 1.0
  text: lean forward, push on the knees with both hands and rise from a chair to standing, emphasizing the rising body
  original: stand up from a chair
  enhanced: lean forward, push on the knees with both hands and rise from a chair to standing, emphasizing the rising body
  category: object_interaction
  source: anyskill
  method: manual
- id: object-018
  weight: 1.0
  text: sit down on a chair, then lift the right leg over the left knee, emphasizing the crossed legs
  original: sit down on a chair and cross the legs
  enhanced: sit down on a chair, then lift the right leg over the left knee, emphasizing the crossed legs
  category: object_interaction
  source: anyskill
  method: manual
- id: object-019
  weight: 1.0
  text: sit on a chair and lean the torso back with both hands behind the head, emphasizing the backward lean
  original: lean back on a chair
  enhanced: sit on a chair and lean the torso back with both hands behind the head, emphasizing the backward lean
  category: object_interaction
  source: anyskill
  method: manual
- id: object-020
  weight: 1.0
  text: bend forward and push both hands ahead at waist height, stepping forward, emphasizing the push
  original: push a chair
  enhanced: bend forward and push both hands ahead at waist height, stepping forward, emphasizing the push
  category: object_interaction
  source: anyskill
  method: manual
- id: object-021
  weight: 1.0
  text: grip a chair back with both hands and pull it back toward the body, emphasizing the pulling arms
  original: pull a chair out from a table
  enhanced: grip a chair back with both hands and pull it back toward the body, emphasizing the pulling arms
  category: object_interaction
  source: anyskill
  method: manual
- id: object-022
  weight: 1.0
  text: lift the right foot onto a chair seat and push up with the right leg, emphasizing the stepping leg
  original: step onto a chair
  enhanced: lift the right foot onto a chair seat and push up with the right leg, emphasizing the stepping leg
  category: object_interaction
  source: anyskill
  method: manual
- id: object-023
  weight: 1.0
  text: walk forward holding a chair in both hands in front of the chest, emphasizing the carrying arms
  original: carry a chair
  enhanced: walk forward holding a chair in both hands in front of the chest, emphasizing the carrying arms
  category: object_interaction
  source: anyskill
  method: manual
- id: object-024
  weight: 1.0
  text: squat down and lift a box with both hands up to the chest, emphasizing the lifting hands
  original: pick up a box
  enhanced: squat down and lift a box with both hands up to the chest, emphasizing the lifting hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-025
  weight: 1.0
  text: bend the knees and lower a box held in both hands down to the ground, emphasizing the lowering hands
  original: put down a box
  enhanced: bend the knees and lower a box held in both hands down to the ground, emphasizing the lowering hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-026
  weight: 1.0
  text: walk forward holding a box against the chest with both arms, emphasizing the carrying arms
  original: carry a box
  enhanced: walk forward holding a box against the chest with both arms, emphasizing the carrying arms
  category: object_interaction
  source: anyskill
  method: manual
- id: object-027
  weight: 1.0
  text: squat down, grip a box with both hands and stand up holding it at the waist, emphasizing the lifting legs
  original: lift a heavy box
  enhanced: squat down, grip a box with both hands and stand up holding it at the waist, emphasizing the lifting legs
  category: object_interaction
  source: anyskill
  method: manual
- id: object-028
  weight: 1.0
  text: lean forward and push both hands against a box at chest height, legs driving, emphasizing the push
  original: push a heavy box
  enhanced: lean forward and push both hands against a box at chest height, legs driving, emphasizing the push
  category: object_interaction
  source: anyskill
  method: manual
- id: object-029
  weight: 1.0
  text: bend forward and pull both hands apart at waist height to open a box, emphasizing the hands pulling apart
  original: open a box
  enhanced: bend forward and pull both hands apart at waist height to open a box, emphasizing the hands pulling apart
  category: object_interaction
  source: anyskill
  method: manual
- id: object-030
  weight: 1.0
  text: swing the right arm back, then throw forward underhand at chest height, emphasizing the throwing arm
  original: throw a pillow
  enhanced: swing the right arm back, then throw forward underhand at chest height, emphasizing the throwing arm
  category: object_interaction
  source: anyskill
  method: manual
- id: object-031
  weight: 1.0
  text: wrap both arms around the chest as if hugging a teddy bear, emphasizing the wrapping arms
  original: hug a teddy bear
  enhanced: wrap both arms around the chest as if hugging a teddy bear, emphasizing the wrapping arms
  category: object_interaction
  source: anyskill
  method: manual
- id: object-032
  weight: 1.0
  text: hold the right fist up above the right shoulder with the elbow bent, emphasizing the raised hand
  original: hold an umbrella
  enhanced: hold the right fist up above the right shoulder with the elbow bent, emphasizing the raised hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-033
  weight: 1.0
  text: hold both hands together at the right shoulder and swing them level across the chest, emphasizing the batting swing
  original: swing a bat
  enhanced: hold both hands together at the right shoulder and swing them level across the chest, emphasizing the batting swing
  category: object_interaction
  source: anyskill
  method: manual
- id: object-034
  weight: 1.0
  text: hold the right hand out at chest height and tip the wrist forward and down, emphasizing the tipping hand
  original: pour water from a bottle
  enhanced: hold the right hand out at chest height and tip the wrist forward and down, emphasizing the tipping hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-035
  weight: 1.0
  text: raise both hands to chest height and push them up above the head, emphasizing the pushing hands
  original: open a window
  enhanced: raise both hands to chest height and push them up above the head, emphasizing the pushing hands
  category: object_interaction
  source: anyskill
  method: manual
- id: object-036
  weight: 1.0
  text: place both hands on a table, lift the right knee up onto it and climb on, emphasizing the lifted knee
  original: climb onto a table
  enhanced: place both hands on a table, lift the right knee up onto it and climb on, emphasizing the lifted knee
  category: object_interaction
  source: anyskill
  method: manual
- id: object-037
  weight: 1.0
  text: sit down on the floor with both legs stretched out in front and hands beside the hips, emphasizing the seated pose
  original: sit on the floor
  enhanced: sit down on the floor with both legs stretched out in front and hands beside the hips, emphasizing the seated pose
  category: object_interaction
  source: anyskill
  method: manual
- id: object-038
  weight: 1.0
  text: lie flat on the back with both arms resting at the sides, emphasizing the body lying flat
  original: lie on a bed
  enhanced: lie flat on the back with both arms resting at the sides, emphasizing the body lying flat
  category: object_interaction
  source: anyskill
  method: manual
- id: object-039
  weight: 1.0
  text: reach the right hand forward at waist height and lift it up to the chest, emphasizing the lifting hand
  original: pick up a cup from the table
  enhanced: reach the right hand forward at waist height and lift it up to the chest, emphasizing the lifting hand
  category: object_interaction
  source: anyskill
  method: manual
- id: object-040
  weight: 1.0
  text: raise the right hand to head height in front and push it forward, emphasizing the reaching arm
  original: put a book on a shelf
  enhanced: raise the right hand to head height in front and push it forward, emphasizing the reaching arm
  category: object_interaction
  source: anyskill
  method: manual
