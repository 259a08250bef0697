# two_level_cluttered: two_level plus things that are not in the map (static: false): books,
# balls, baskets and shelves on the lower level; a table, a plant and a cabinet upstairs; a person
# walking laps on the lower level and a ball rolling across the robot's way.
extends: two_level.yaml
name: two_level_cluttered

materials:
  shelf_wood: {kind: wood, color: [0.55, 0.38, 0.2], color2: [0.7, 0.52, 0.3], scale: 0.02, contrast: 0.3}
  book_red: {kind: solid, color: [0.6, 0.08, 0.06]}
  book_green: {kind: solid, color: [0.1, 0.4, 0.15]}
  book_cream: {kind: noise, color: [0.8, 0.75, 0.6], color2: [0.9, 0.86, 0.72], scale: 0.02, contrast: 0.2}
  ball_checker: {kind: checker, color: [0.85, 0.1, 0.1], color2: [0.95, 0.95, 0.9], scale: 0.05}
  ball_yellow: {kind: solid, color: [0.9, 0.75, 0.05]}
  basket_weave: {kind: tiles, color: [0.6, 0.45, 0.25], color2: [0.3, 0.2, 0.1], scale: 0.02, contrast: 0.3}
  cabinet_white: {kind: noise, color: [0.8, 0.8, 0.78], color2: [0.88, 0.88, 0.86], scale: 0.1, contrast: 0.1}
  leaves: {kind: noise, color: [0.05, 0.25, 0.05], color2: [0.2, 0.5, 0.15], scale: 0.02, contrast: 0.4}
  terracotta: {kind: solid, color: [0.55, 0.25, 0.12]}
  clothes: {kind: noise, color: [0.15, 0.2, 0.45], color2: [0.3, 0.35, 0.6], scale: 0.05, contrast: 0.3}

objects:
  # ---- lower level ----
  - {name: shelf_west, type: box, size: [0.3, 0.8, 0.9], pose: {xyz: [0.16, 3.45, 0.0]}, material: shelf_wood, static: false}
  - {name: shelf_hallway, type: box, size: [0.8, 0.3, 0.6], pose: {xyz: [3.0, 1.0, 0.0]}, material: shelf_wood, static: false}
  - {name: book_1, type: box, size: [0.2, 0.14, 0.03], pose: {xyz: [1.5, 2.45, 0.0], yaw_deg: 20}, material: book_red, static: false}
  - {name: book_2, type: box, size: [0.22, 0.16, 0.025], pose: {xyz: [2.2, 1.9, 0.0], yaw_deg: -35}, material: book_green, static: false}
  - {name: book_3, type: box, size: [0.2, 0.15, 0.04], pose: {xyz: [2.21, 1.9, 0.025], yaw_deg: -10}, material: book_cream, static: false}
  - {name: book_4, type: box, size: [0.24, 0.17, 0.035], pose: {xyz: [1.0, 1.45, 0.0], yaw_deg: 60}, material: book_cream, static: false}
  - {name: ball_small, type: sphere, radius: 0.06, pose: {xyz: [1.8, 1.5, 0.06]}, material: ball_yellow, static: false}
  - {name: ball_large, type: sphere, radius: 0.1, pose: {xyz: [3.2, 2.45, 0.1]}, material: ball_checker, static: false}
  - {name: basket_corner, type: cylinder, radius: 0.15, height: 0.2, pose: {xyz: [0.45, 0.45, 0.0]}, material: basket_weave, static: false}
  - {name: basket_hallway, type: cylinder, radius: 0.12, height: 0.15, pose: {xyz: [2.0, 0.17, 0.0]}, material: basket_weave, static: false}

  # ---- upper level (carpet top at z = 0.254) ----
  - {name: table_top, type: box, size: [0.6, 0.4, 0.03], pose: {xyz: [5.3, 1.0, 0.654]}, material: shelf_wood, static: false}
  - {name: table_leg_1, type: box, size: [0.03, 0.03, 0.4], pose: {xyz: [5.03, 0.83, 0.254]}, material: shelf_wood, static: false}
  - {name: table_leg_2, type: box, size: [0.03, 0.03, 0.4], pose: {xyz: [5.57, 0.83, 0.254]}, material: shelf_wood, static: false}
  - {name: table_leg_3, type: box, size: [0.03, 0.03, 0.4], pose: {xyz: [5.03, 1.17, 0.254]}, material: shelf_wood, static: false}
  - {name: table_leg_4, type: box, size: [0.03, 0.03, 0.4], pose: {xyz: [5.57, 1.17, 0.254]}, material: shelf_wood, static: false}
  - {name: plant_pot, type: cylinder, radius: 0.12, height: 0.22, pose: {xyz: [5.7, 3.6, 0.254]}, material: terracotta, static: false}
  - {name: plant_leaves, type: sphere, radius: 0.2, pose: {xyz: [5.7, 3.6, 0.64]}, material: leaves, static: false}
  - {name: cabinet, type: box, size: [0.4, 0.6, 0.7], pose: {xyz: [5.78, 2.3, 0.254]}, material: cabinet_white, static: false}

  # ---- scripted ----
  - name: person
    type: person
    size: [0.28, 0.45, 1.75]
    material: clothes
    motion: {kind: walk, waypoints: [[1.6, 2.75, 0.0], [3.6, 2.75, 0.0], [3.6, 1.6, 0.0], [1.6, 1.6, 0.0]], speed: 0.6, start_time: 1.0, loop: true}
  - name: rolling_ball
    type: sphere
    radius: 0.08
    material: ball_checker
    motion: {kind: roll, waypoints: [[1.3, 0.95, 0.08], [1.3, 3.05, 0.08]], speed: 0.3, loop: true}
