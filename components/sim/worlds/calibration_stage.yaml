# calibration_stage: a plain room with even light for the kinematic calibration (thesis ch. 2).
# The robot's torso is held at 0.45 m (fixed_base: no walking) so that it can move its arms and
# legs freely in front of its top camera and show the end-effector checkerboards.
name: calibration_stage
bounds: {min: [-0.15, -0.15, -0.1], max: [3.15, 3.15, 2.1]}
background: [0.7, 0.7, 0.72]
light: {direction: [-0.1, 0.05, -1.0], intensity: 0.35, ambient: 0.6}
robot: {x: 1.2, y: 1.5, theta_deg: 0, fixed_base: true, fixed_base_height: 0.45}

materials:
  grey_floor: {kind: noise, color: [0.34, 0.34, 0.35], color2: [0.4, 0.4, 0.41], scale: 0.5, contrast: 0.1}
  matt_wall: {kind: noise, color: [0.6, 0.62, 0.64], color2: [0.66, 0.68, 0.7], scale: 0.4, contrast: 0.1}

objects:
  - {name: floor, type: box, size: [3.0, 3.0, 0.05], pose: {xyz: [1.5, 1.5, -0.05]}, material: grey_floor, walkable: true}
  - {name: wall_south, type: box, size: [3.2, 0.1, 2.0], pose: {xyz: [1.5, -0.05, 0.0]}, material: matt_wall}
  - {name: wall_north, type: box, size: [3.2, 0.1, 2.0], pose: {xyz: [1.5, 3.05, 0.0]}, material: matt_wall}
  - {name: wall_west, type: box, size: [0.1, 3.0, 2.0], pose: {xyz: [-0.05, 1.5, 0.0]}, material: matt_wall}
  - {name: wall_east, type: box, size: [0.1, 3.0, 2.0], pose: {xyz: [3.05, 1.5, 0.0]}, material: matt_wall}
