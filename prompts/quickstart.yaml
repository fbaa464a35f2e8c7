format: anyskill-prompts
version: 1
name: quickstart
description: Three short skills for a first toy run.
texts:
- id: quick-001
  weight: 1.0
  text: raise both arms straight up above the head, emphasizing the raised arms
  original: raise both arms
  enhanced: raise both arms straight up above the head, emphasizing the raised arms
  category: quickstart
  source: anyskill
  method: manual
- id: quick-002
  weight: 1.0
  text: raise the right hand beside the head and wave it side to side, emphasizing the waving hand
  original: wave the right hand
  enhanced: raise the right hand beside the head and wave it side to side, emphasizing the waving hand
  category: quickstart
  source: anyskill
  method: manual
- id: quick-003
  weight: 1.0
  text: kick the right leg forward up to waist height, emphasizing the kick
  original: kick forward
  enhanced: kick the right leg forward up to waist height, emphasizing the kick
  category: quickstart
  source: anyskill
  method: manual
