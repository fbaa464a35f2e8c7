format: anyskill-prompts
version: 1
name: everyday
description: Everyday actions at home and outside.
texts:
- id: everyday-001
  weight: 1.0
  text: raise the right hand to the mouth and tilt the head back as if drinking from a cup, emphasizing the hand at the mouth
  original: drink from a cup
  enhanced: raise the right hand to the mouth and tilt the head back as if drinking from a cup, emphasizing the hand at the mouth
  category: everyday
  source: anyskill
  method: manual
- id: everyday-002
  weight: 1.0
  text: bring the right hand from the waist up to the mouth again and again, emphasizing the hand moving to the mouth
  original: eat with a spoon
  enhanced: bring the right hand from the waist up to the mouth again and again, emphasizing the hand moving to the mouth
  category: everyday
  source: anyskill
  method: manual
- id: everyday-003
  weight: 1.0
  text: hold the right hand at the mouth and move it quickly side to side, emphasizing the brushing hand
  original: brush the teeth
  enhanced: hold the right hand at the mouth and move it quickly side to side, emphasizing the brushing hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-004
  weight: 1.0
  text: run the right hand from the top of the head down the back of the head, emphasizing the hand over the head
  original: comb the hair
  enhanced: run the right hand from the top of the head down the back of the head, emphasizing the hand over the head
  category: everyday
  source: anyskill
  method: manual
- id: everyday-005
  weight: 1.0
  text: hold both hands in front of the waist and rub them together, emphasizing the rubbing hands
  original: wash the hands
  enhanced: hold both hands in front of the waist and rub them together, emphasizing the rubbing hands
  category: everyday
  source: anyskill
  method: manual
- id: everyday-006
  weight: 1.0
  text: press both hands to the face and move them up and down, emphasizing the hands on the face
  original: wipe the face with a towel
  enhanced: press both hands to the face and move them up and down, emphasizing the hands on the face
  category: everyday
  source: anyskill
  method: manual
- id: everyday-007
  weight: 1.0
  text: raise both hands above the head and lower them onto the top of the head, emphasizing the hands on the head
  original: put on a hat
  enhanced: raise both hands above the head and lower them onto the top of the head, emphasizing the hands on the head
  category: everyday
  source: anyskill
  method: manual
- id: everyday-008
  weight: 1.0
  text: pull both arms back behind the body one at a time, shoulders rolling back, emphasizing the arms pulling back
  original: take off a jacket
  enhanced: pull both arms back behind the body one at a time, shoulders rolling back, emphasizing the arms pulling back
  category: everyday
  source: anyskill
  method: manual
- id: everyday-009
  weight: 1.0
  text: bend down on the right knee and reach both hands to the left foot, emphasizing the hands at the foot
  original: tie the shoelaces
  enhanced: bend down on the right knee and reach both hands to the left foot, emphasizing the hands at the foot
  category: everyday
  source: anyskill
  method: manual
- id: everyday-010
  weight: 1.0
  text: raise the left wrist in front of the chest and bend the head down to look at it, emphasizing the raised wrist
  original: look at a watch
  enhanced: raise the left wrist in front of the chest and bend the head down to look at it, emphasizing the raised wrist
  category: everyday
  source: anyskill
  method: manual
- id: everyday-011
  weight: 1.0
  text: hold the right hand against the right ear with the elbow bent, emphasizing the hand at the ear
  original: talk on the phone
  enhanced: hold the right hand against the right ear with the elbow bent, emphasizing the hand at the ear
  category: everyday
  source: anyskill
  method: manual
- id: everyday-012
  weight: 1.0
  text: hold both hands in front of the waist with bent elbows and tap the fingers quickly, emphasizing the tapping fingers
  original: type on a keyboard
  enhanced: hold both hands in front of the waist with bent elbows and tap the fingers quickly, emphasizing the tapping fingers
  category: everyday
  source: anyskill
  method: manual
- id: everyday-013
  weight: 1.0
  text: hold both hands together in front of the chest with the head bent down, emphasizing the hands holding a book
  original: read a book
  enhanced: hold both hands together in front of the chest with the head bent down, emphasizing the hands holding a book
  category: everyday
  source: anyskill
  method: manual
- id: everyday-014
  weight: 1.0
  text: raise the right hand to head height in front and move it side to side, emphasizing the writing hand
  original: write on a board
  enhanced: raise the right hand to head height in front and move it side to side, emphasizing the writing hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-015
  weight: 1.0
  text: hold both hands together low on one side and swing them across the floor, emphasizing the sweeping arms
  original: sweep the floor
  enhanced: hold both hands together low on one side and swing them across the floor, emphasizing the sweeping arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-016
  weight: 1.0
  text: hold both hands together in front and push them forward and back along the floor, emphasizing the mopping arms
  original: mop the floor
  enhanced: hold both hands together in front and push them forward and back along the floor, emphasizing the mopping arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-017
  weight: 1.0
  text: push the right hand forward and pull it back low in front of the body, stepping forward, emphasizing the pushing arm
  original: vacuum the carpet
  enhanced: push the right hand forward and pull it back low in front of the body, stepping forward, emphasizing the pushing arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-018
  weight: 1.0
  text: bend forward and move the right hand in circles at waist height, emphasizing the wiping hand
  original: wipe a table
  enhanced: bend forward and move the right hand in circles at waist height, emphasizing the wiping hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-019
  weight: 1.0
  text: hold the right arm out in front and tip the hand downward, emphasizing the tipped hand
  original: water the plants
  enhanced: hold the right arm out in front and tip the hand downward, emphasizing the tipped hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-020
  weight: 1.0
  text: reach both hands forward together and pull them back toward the feet, emphasizing the raking arms
  original: rake the leaves
  enhanced: reach both hands forward together and pull them back toward the feet, emphasizing the raking arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-021
  weight: 1.0
  text: push both hands down in front, step on with the right foot, then lift and toss to the side, emphasizing the digging arms
  original: dig with a shovel
  enhanced: push both hands down in front, step on with the right foot, then lift and toss to the side, emphasizing the digging arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-022
  weight: 1.0
  text: raise the right fist to shoulder height and bring it down hard in front of the chest again and again, emphasizing the hammering arm
  original: hammer a nail
  enhanced: raise the right fist to shoulder height and bring it down hard in front of the chest again and again, emphasizing the hammering arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-023
  weight: 1.0
  text: push the right hand forward and pull it back at waist height with the left hand holding steady, emphasizing the sawing arm
  original: saw a piece of wood
  enhanced: push the right hand forward and pull it back at waist height with the left hand holding steady, emphasizing the sawing arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-024
  weight: 1.0
  text: move the right hand up and down in front of the face with the arm extended, emphasizing the painting arm
  original: paint a wall
  enhanced: move the right hand up and down in front of the face with the arm extended, emphasizing the painting arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-025
  weight: 1.0
  text: stand with both hands in front of the waist, stirring in circles with the right hand, emphasizing the stirring hand
  original: cook at a stove
  enhanced: stand with both hands in front of the waist, stirring in circles with the right hand, emphasizing the stirring hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-026
  weight: 1.0
  text: move the right hand in small circles in front of the waist, emphasizing the stirring hand
  original: stir a pot
  enhanced: move the right hand in small circles in front of the waist, emphasizing the stirring hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-027
  weight: 1.0
  text: raise the right fist to head height and tap it forward three times, emphasizing the knocking fist
  original: knock on a door
  enhanced: raise the right fist to head height and tap it forward three times, emphasizing the knocking fist
  category: everyday
  source: anyskill
  method: manual
- id: everyday-028
  weight: 1.0
  text: raise the right hand above the head and shake it side to side, emphasizing the ringing hand
  original: ring a bell
  enhanced: raise the right hand above the head and shake it side to side, emphasizing the ringing hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-029
  weight: 1.0
  text: stretch both arms up and back with the mouth wide open and head tilted back, emphasizing the stretching arms
  original: yawn
  enhanced: stretch both arms up and back with the mouth wide open and head tilted back, emphasizing the stretching arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-030
  weight: 1.0
  text: bend the head and torso forward suddenly with the right hand over the nose, emphasizing the sudden bend
  original: sneeze
  enhanced: bend the head and torso forward suddenly with the right hand over the nose, emphasizing the sudden bend
  category: everyday
  source: anyskill
  method: manual
- id: everyday-031
  weight: 1.0
  text: stretch both arms straight up above the head and arch the back, emphasizing the stretched arms
  original: stretch after waking up
  enhanced: stretch both arms straight up above the head and arch the back, emphasizing the stretched arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-032
  weight: 1.0
  text: sit up, swing both legs to the side and stand up, emphasizing the rising body
  original: get out of bed
  enhanced: sit up, swing both legs to the side and stand up, emphasizing the rising body
  category: everyday
  source: anyskill
  method: manual
- id: everyday-033
  weight: 1.0
  text: hold both hands out in front at waist height and bring them together, emphasizing the folding hands
  original: fold the laundry
  enhanced: hold both hands out in front at waist height and bring them together, emphasizing the folding hands
  category: everyday
  source: anyskill
  method: manual
- id: everyday-034
  weight: 1.0
  text: reach both hands up above the head and pinch the fingers together, emphasizing the raised hands
  original: hang clothes on a line
  enhanced: reach both hands up above the head and pinch the fingers together, emphasizing the raised hands
  category: everyday
  source: anyskill
  method: manual
- id: everyday-035
  weight: 1.0
  text: walk forward holding the right hand down at the side as if carrying a bag, emphasizing the lowered arm
  original: carry a bag
  enhanced: walk forward holding the right hand down at the side as if carrying a bag, emphasizing the lowered arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-036
  weight: 1.0
  text: walk forward with both hands pushing straight ahead at waist height, emphasizing the pushing arms
  original: push a cart
  enhanced: walk forward with both hands pushing straight ahead at waist height, emphasizing the pushing arms
  category: everyday
  source: anyskill
  method: manual
- id: everyday-037
  weight: 1.0
  text: walk forward with the right arm stretched back behind the body, leaning forward, emphasizing the pulling arm
  original: pull a wagon
  enhanced: walk forward with the right arm stretched back behind the body, leaning forward, emphasizing the pulling arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-038
  weight: 1.0
  text: walk forward with the right arm stretched out in front holding a leash, emphasizing the outstretched arm
  original: walk a dog
  enhanced: walk forward with the right arm stretched out in front holding a leash, emphasizing the outstretched arm
  category: everyday
  source: anyskill
  method: manual
- id: everyday-039
  weight: 1.0
  text: bend forward and toss the right hand out low in front of the body, emphasizing the tossing hand
  original: feed the birds
  enhanced: bend forward and toss the right hand out low in front of the body, emphasizing the tossing hand
  category: everyday
  source: anyskill
  method: manual
- id: everyday-040
  weight: 1.0
  text: hold the right arm up high in front of the face and tilt the head, emphasizing the raised arm
  original: take a selfie
  enhanced: hold the right arm up high in front of the face and tilt the head, emphasizing the raised arm
  category: everyday
  source: anyskill
  method: manual
