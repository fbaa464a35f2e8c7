format: anyskill-prompts
version: 1
name: locomotion
description: 'Moving through space: walking, running, jumping, turning, crawling.'
texts:
- id: locomotion-001
  weight: 1.0
  text: walk forward with long steps and both arms swinging, emphasizing the walking stride
  original: walk forward
  enhanced: walk forward with long steps and both arms swinging, emphasizing the walking stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-002
  weight: 1.0
  text: walk backward with long steps and both arms swinging, emphasizing the walking stride
  original: walk backward
  enhanced: walk backward with long steps and both arms swinging, emphasizing the walking stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-003
  weight: 1.0
  text: walk forward in a wide circle, turning slightly to the left with each step and swinging both arms, emphasizing the circular path
  original: walk in a circle
  enhanced: walk forward in a wide circle, turning slightly to the left with each step and swinging both arms, emphasizing the circular path
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-004
  weight: 1.0
  text: walk to the left with long steps and both arms swinging, emphasizing the walking stride
  original: walk to the left
  enhanced: walk to the left with long steps and both arms swinging, emphasizing the walking stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-005
  weight: 1.0
  text: walk forward slowly with short steps and both arms swinging gently, emphasizing the slow stride
  original: walk slowly
  enhanced: walk forward slowly with short steps and both arms swinging gently, emphasizing the slow stride
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-006
  weight: 1.0
  text: walk forward on the toes with both heels lifted off the ground, emphasizing the raised heels
  original: walk on tiptoes
  enhanced: walk forward on the toes with both heels lifted off the ground, emphasizing the raised heels
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-007
  weight: 1.0
  text: march in place lifting the knees high, emphasizing the high marching knees
  original: march in place
  enhanced: march in place lifting the knees high, emphasizing the high marching knees
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-008
  weight: 1.0
  text: march forward lifting the knees high, emphasizing the high marching knees
  original: march forward
  enhanced: march forward lifting the knees high, emphasizing the high marching knees
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-009
  weight: 1.0
  text: run forward with the knees high and both arms pumping, emphasizing the running stride
  original: run forward
  enhanced: run forward with the knees high and both arms pumping, emphasizing the running stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-010
  weight: 1.0
  text: run in a circle with the knees high and both arms pumping, emphasizing the running stride
  original: run in a circle
  enhanced: run in a circle with the knees high and both arms pumping, emphasizing the running stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-011
  weight: 1.0
  text: jog forward at an easy pace with both arms bent at the sides, emphasizing the jogging stride
  original: jog
  enhanced: jog forward at an easy pace with both arms bent at the sides, emphasizing the jogging stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-012
  weight: 1.0
  text: jog in place with both arms bent at the sides, emphasizing the jogging stride
  original: jog in place
  enhanced: jog in place with both arms bent at the sides, emphasizing the jogging stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-013
  weight: 1.0
  text: sprint forward fast with the knees high and both arms pumping, emphasizing the running stride
  original: sprint
  enhanced: sprint forward fast with the knees high and both arms pumping, emphasizing the running stride
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-014
  weight: 1.0
  text: jump straight up off the ground with both feet, emphasizing the jump off the ground
  original: jump
  enhanced: jump straight up off the ground with both feet, emphasizing the jump off the ground
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-015
  weight: 1.0
  text: jump forward with both feet, emphasizing the jump off the ground
  original: jump forward
  enhanced: jump forward with both feet, emphasizing the jump off the ground
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-016
  weight: 1.0
  text: jump backward with both feet, emphasizing the jump off the ground
  original: jump backward
  enhanced: jump backward with both feet, emphasizing the jump off the ground
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-017
  weight: 1.0
  text: jump forward over a low obstacle, tucking both knees up toward the chest, emphasizing the jump over
  original: jump over an obstacle
  enhanced: jump forward over a low obstacle, tucking both knees up toward the chest, emphasizing the jump over
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-018
  weight: 1.0
  text: hop forward on the right foot, emphasizing the hop
  original: hop on one foot
  enhanced: hop forward on the right foot, emphasizing the hop
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-019
  weight: 1.0
  text: hop forward on the left foot, emphasizing the hop
  original: hop on the left foot
  enhanced: hop forward on the left foot, emphasizing the hop
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-020
  weight: 1.0
  text: skip forward with the knees lifted high, emphasizing the skipping steps
  original: skip forward
  enhanced: skip forward with the knees lifted high, emphasizing the skipping steps
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-021
  weight: 1.0
  text: leap forward about one meter pushing off with both feet, emphasizing the leap
  original: leap
  enhanced: leap forward about one meter pushing off with both feet, emphasizing the leap
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-022
  weight: 1.0
  text: step sideways to the right with the right foot, then bring the left foot next to it, emphasizing the sideways step
  original: side step to the right
  enhanced: step sideways to the right with the right foot, then bring the left foot next to it, emphasizing the sideways step
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-023
  weight: 1.0
  text: shuffle to the left with both feet, emphasizing the sideways steps
  original: shuffle to the left
  enhanced: shuffle to the left with both feet, emphasizing the sideways steps
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-024
  weight: 1.0
  text: crawl forward on both hands and knees, moving the opposite hand and knee together, emphasizing the crawl on hands and knees
  original: crawl
  enhanced: crawl forward on both hands and knees, moving the opposite hand and knee together, emphasizing the crawl on hands and knees
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-025
  weight: 1.0
  text: crawl forward on hands and knees, emphasizing the crawl on hands and knees
  original: crawl on hands and knees
  enhanced: crawl forward on hands and knees, emphasizing the crawl on hands and knees
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-026
  weight: 1.0
  text: climb a ladder upward, reaching up with one hand while lifting the opposite knee, emphasizing the climbing reach
  original: climb a ladder
  enhanced: climb a ladder upward, reaching up with one hand while lifting the opposite knee, emphasizing the climbing reach
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-027
  weight: 1.0
  text: climb stairs upward, lifting each knee high and pushing down with the front leg, emphasizing the climbing legs
  original: climb stairs
  enhanced: climb stairs upward, lifting each knee high and pushing down with the front leg, emphasizing the climbing legs
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-028
  weight: 1.0
  text: walk up the stairs, lifting each knee high to step onto the next step, emphasizing the climbing legs
  original: walk up the stairs
  enhanced: walk up the stairs, lifting each knee high to step onto the next step, emphasizing the climbing legs
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-029
  weight: 1.0
  text: turn around pivoting on both feet, emphasizing the full turn
  original: turn around
  enhanced: turn around pivoting on both feet, emphasizing the full turn
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-030
  weight: 1.0
  text: turn the whole body to the left by ninety degrees, pivoting on both feet, emphasizing the turn to the left
  original: turn left
  enhanced: turn the whole body to the left by ninety degrees, pivoting on both feet, emphasizing the turn to the left
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-031
  weight: 1.0
  text: spin around to the left in a full circle on both feet with the arms held out, emphasizing the full turn
  original: spin
  enhanced: spin around to the left in a full circle on both feet with the arms held out, emphasizing the full turn
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-032
  weight: 1.0
  text: spin around three times pivoting on both feet, emphasizing the full turn
  original: spin around three times
  enhanced: spin around three times pivoting on both feet, emphasizing the full turn
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-033
  weight: 1.0
  text: walk forward with long steps, then stop suddenly with both feet planted side by side, emphasizing the sudden stop
  original: walk and then stop suddenly
  enhanced: walk forward with long steps, then stop suddenly with both feet planted side by side, emphasizing the sudden stop
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-034
  weight: 1.0
  text: run forward with the knees high, then stop abruptly with both feet planted and arms still, emphasizing the sudden stop
  original: run and then stop
  enhanced: run forward with the knees high, then stop abruptly with both feet planted and arms still, emphasizing the sudden stop
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-035
  weight: 1.0
  text: step forward with the right foot, emphasizing the step
  original: step forward
  enhanced: step forward with the right foot, emphasizing the step
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-036
  weight: 1.0
  text: step back with the right foot, emphasizing the step
  original: step back
  enhanced: step back with the right foot, emphasizing the step
  category: locomotion
  source: anyskill
  method: rules
  model: rules-v1
- id: locomotion-037
  weight: 1.0
  text: take three steps forward, leading with the right foot and swinging both arms, emphasizing the forward steps
  original: take a few steps forward
  enhanced: take three steps forward, leading with the right foot and swinging both arms, emphasizing the forward steps
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-038
  weight: 1.0
  text: walk forward slowly with stiff legs and both arms stretched straight out in front, emphasizing the outstretched arms
  original: walk like a zombie
  enhanced: walk forward slowly with stiff legs and both arms stretched straight out in front, emphasizing the outstretched arms
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-039
  weight: 1.0
  text: walk forward on tiptoes with small steps, heels lifted and arms held close to the body, emphasizing the raised heels
  original: tiptoe quietly
  enhanced: walk forward on tiptoes with small steps, heels lifted and arms held close to the body, emphasizing the raised heels
  category: locomotion
  source: anyskill
  method: manual
- id: locomotion-040
  weight: 1.0
  text: walk forward with a limp, dragging the stiff right leg behind the left, emphasizing the dragging leg
  original: limp forward
  enhanced: walk forward with a limp, dragging the stiff right leg behind the left, emphasizing the dragging leg
  category: locomotion
  source: anyskill
  method: manual
