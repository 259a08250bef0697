# clutter_course: the obstacles of thesis ch. 5 in a row along +x, each across the whole room
# (x 0 .. 5.6 m, y 0 .. 2 m), so the robot must deal with every one:
#   x 1.2    a bar 6 cm high and 4 cm deep: step over it
#   x 2.0    two 5 cm steps up (0.3 m treads) onto a 0.5 m landing, then two steps down to x 3.7
#   x 4.5    a passage: 0.30 m wide at arm height (0.12 .. 0.40 m) - too narrow for the Nao
#            facing forward (its walking arms span ~0.37 m, the IHMs 0.39-0.40 m with their
#            margin), wide enough sideways: the footstep planner's narrowest sideways plan needs
#            0.26 m on an exact map (docs/footstep_planning.md), and 4 cm are left for the
#            camera-built map's errors - and 0.35 m wide at foot level
name: clutter_course
bounds: {min: [-0.15, -0.15, -0.1], max: [5.75, 2.15, 1.6]}
light: {direction: [-0.3, 0.2, -1.0], intensity: 0.6, ambient: 0.4}
robot: {x: 0.4, y: 1.0, theta_deg: 0}

materials:
  floor_tiles: {kind: tiles, color: [0.62, 0.58, 0.5], color2: [0.3, 0.29, 0.27], scale: 0.25, contrast: 0.2}
  wall_paint: {kind: noise, color: [0.7, 0.72, 0.74], color2: [0.84, 0.85, 0.86], scale: 0.2, contrast: 0.25}
  bar_red: {kind: wood, color: [0.55, 0.12, 0.08], color2: [0.7, 0.2, 0.12], scale: 0.01, contrast: 0.2}
  step_grey: {kind: noise, color: [0.3, 0.34, 0.42], color2: [0.45, 0.5, 0.58], scale: 0.03, contrast: 0.35}
  passage_yellow: {kind: noise, color: [0.75, 0.6, 0.1], color2: [0.85, 0.72, 0.2], scale: 0.05, contrast: 0.3}
  passage_base: {kind: noise, color: [0.35, 0.28, 0.1], color2: [0.5, 0.42, 0.18], scale: 0.05, contrast: 0.3}
  poster_course: {kind: image, image: textures/poster_course.png, image_size: 0.8}

objects:
  - {name: floor, type: box, size: [5.6, 2.0, 0.05], pose: {xyz: [2.8, 1.0, -0.05]}, material: floor_tiles, walkable: true}
  - {name: wall_south, type: box, size: [5.8, 0.1, 1.5], pose: {xyz: [2.8, -0.05, 0.0]}, material: wall_paint}
  - {name: wall_north, type: box, size: [5.8, 0.1, 1.5], pose: {xyz: [2.8, 2.05, 0.0]}, material: wall_paint}
  - {name: wall_west, type: box, size: [0.1, 2.0, 1.5], pose: {xyz: [-0.05, 1.0, 0.0]}, material: wall_paint}
  - {name: wall_east, type: box, size: [0.1, 2.0, 1.5], pose: {xyz: [5.65, 1.0, 0.0]}, material: wall_paint}
  - {name: poster_end, type: box, size: [0.8, 0.006, 0.6], pose: {xyz: [5.597, 1.0, 0.45], yaw_deg: -90}, material: poster_course}

  # The bar: step over it (thesis step-over action: up to 6 cm high and 6 cm wide).
  - {name: bar, type: box, size: [0.04, 2.0, 0.06], pose: {xyz: [1.2, 1.0, 0.0]}, material: bar_red}

  # Two 5 cm steps up, a landing at 10 cm, two steps down.
  - {name: steps_up, type: stairs, steps: 2, step_height: 0.05, step_depth: 0.3, width: 2.0, pose: {xyz: [2.0, 1.0, 0.0]}, material: step_grey, walkable: true}
  - {name: landing, type: box, size: [0.5, 2.0, 0.1], pose: {xyz: [2.85, 1.0, 0.0]}, material: step_grey, walkable: true}
  - {name: steps_down, type: stairs, steps: 2, step_height: 0.05, step_depth: 0.3, width: 2.0, pose: {xyz: [3.7, 1.0, 0.0], yaw_deg: 180}, material: step_grey, walkable: true}

  # The passage (x 4.4 .. 4.7), centred on y = 1: a wide gap at foot level, a narrow one above.
  - {name: passage_foot_left, type: box, size: [0.3, 0.825, 0.12], pose: {xyz: [4.55, 1.5875, 0.0]}, material: passage_base}
  - {name: passage_foot_right, type: box, size: [0.3, 0.825, 0.12], pose: {xyz: [4.55, 0.4125, 0.0]}, material: passage_base}
  - {name: passage_arm_left, type: box, size: [0.3, 0.85, 0.28], pose: {xyz: [4.55, 1.575, 0.12]}, material: passage_yellow}
  - {name: passage_arm_right, type: box, size: [0.3, 0.85, 0.28], pose: {xyz: [4.55, 0.425, 0.12]}, material: passage_yellow}
