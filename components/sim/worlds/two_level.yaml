# two_level: a lab scaled to the Nao with two floor levels (like thesis Fig. 4.2).
# Lower level (z = 0, parquet) with a hallway along the south wall; a ramp of 5.5 deg along the
# north wall up to the upper level (z = 0.25 m, carpet) in the east, which has a railing along its
# open edge and along the ramp's high end. Everything here is static: it is the map.
# Room: x 0 .. 6 m, y 0 .. 4 m. The robot starts on the lower level facing east.
name: two_level
bounds: {min: [-0.15, -0.15, -0.1], max: [6.15, 4.15, 2.1]}
background: [0.55, 0.6, 0.68]
light: {direction: [-0.35, -0.25, -1.0], intensity: 0.65, ambient: 0.4}
robot: {x: 0.6, y: 2.0, theta_deg: 0}

materials:
  oak_parquet: {kind: parquet, color: [0.42, 0.25, 0.12], color2: [0.62, 0.42, 0.22], scale: 0.09, contrast: 0.35}
  blue_carpet: {kind: carpet, color: [0.14, 0.2, 0.34], color2: [0.19, 0.26, 0.42], scale: 0.15, contrast: 0.3}
  ramp_rubber: {kind: noise, color: [0.25, 0.3, 0.26], color2: [0.42, 0.47, 0.4], scale: 0.04, contrast: 0.4}
  plaster: {kind: noise, color: [0.72, 0.7, 0.64], color2: [0.86, 0.84, 0.78], scale: 0.25, contrast: 0.25}
  hallway_paint: {kind: noise, color: [0.5, 0.62, 0.7], color2: [0.66, 0.76, 0.82], scale: 0.15, contrast: 0.25}
  platform_wood: {kind: wood, color: [0.3, 0.18, 0.09], color2: [0.5, 0.33, 0.17], scale: 0.03, contrast: 0.3}
  railing_metal: {kind: solid, color: [0.55, 0.56, 0.6]}
  poster_lab: {kind: image, image: textures/poster_lab.png, image_size: 0.8}
  poster_stairs: {kind: image, image: textures/poster_stairs.png, image_size: 0.6}

objects:
  # ---- floors ----
  - {name: floor_lower, type: box, size: [6.0, 4.0, 0.05], pose: {xyz: [3.0, 2.0, -0.05]}, material: oak_parquet, walkable: true}
  - {name: upper_level, type: box, size: [1.8, 4.0, 0.25], pose: {xyz: [5.1, 2.0, 0.0]}, material: platform_wood, walkable: true}
  - {name: upper_carpet, type: box, size: [1.8, 4.0, 0.004], pose: {xyz: [5.1, 2.0, 0.25]}, material: blue_carpet, walkable: true}
  # Rises 0.25 m over 2.6 m (5.5 deg) from x = 1.6 to the upper level's edge at x = 4.2.
  - {name: ramp, type: ramp, size: [2.6, 0.8, 0.254], pose: {xyz: [1.6, 3.55, 0.0]}, material: ramp_rubber, walkable: true}

  # ---- walls (2 m high) and the hallway ----
  - {name: wall_south, type: box, size: [6.2, 0.1, 2.0], pose: {xyz: [3.0, -0.05, 0.0]}, material: plaster}
  - {name: wall_north, type: box, size: [6.2, 0.1, 2.0], pose: {xyz: [3.0, 4.05, 0.0]}, material: plaster}
  - {name: wall_west, type: box, size: [0.1, 4.0, 2.0], pose: {xyz: [-0.05, 2.0, 0.0]}, material: plaster}
  - {name: wall_east, type: box, size: [0.1, 4.0, 2.0], pose: {xyz: [6.05, 2.0, 0.0]}, material: plaster}
  # A 0.76 m wide hallway along the south wall, open at both ends (x 1.2 .. 3.6).
  - {name: hallway_wall, type: box, size: [2.4, 0.08, 1.2], pose: {xyz: [2.4, 0.8, 0.0]}, material: hallway_paint}

  # ---- railing along the upper level's edge (x = 4.2, y 0 .. 3.15) ----
  - {name: rail_top, type: box, size: [0.03, 3.1, 0.03], pose: {xyz: [4.225, 1.6, 0.57]}, material: railing_metal}
  - {name: rail_middle, type: box, size: [0.02, 3.1, 0.02], pose: {xyz: [4.225, 1.6, 0.42]}, material: railing_metal}
  - {name: rail_post_1, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 0.1, 0.25]}, material: railing_metal}
  - {name: rail_post_2, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 0.6, 0.25]}, material: railing_metal}
  - {name: rail_post_3, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 1.1, 0.25]}, material: railing_metal}
  - {name: rail_post_4, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 1.6, 0.25]}, material: railing_metal}
  - {name: rail_post_5, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 2.1, 0.25]}, material: railing_metal}
  - {name: rail_post_6, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 2.6, 0.25]}, material: railing_metal}
  - {name: rail_post_7, type: box, size: [0.03, 0.03, 0.35], pose: {xyz: [4.225, 3.1, 0.25]}, material: railing_metal}
  # ---- railing along the ramp's open side where it is high (x 2.6 .. 4.2, y = 3.13) ----
  - {name: ramp_post_1, type: box, size: [0.03, 0.03, 0.45], pose: {xyz: [2.6, 3.13, 0.0]}, material: railing_metal}
  - {name: ramp_post_2, type: box, size: [0.03, 0.03, 0.52], pose: {xyz: [3.4, 3.13, 0.0]}, material: railing_metal}
  - {name: ramp_post_3, type: box, size: [0.03, 0.03, 0.6], pose: {xyz: [4.18, 3.13, 0.0]}, material: railing_metal}
  - {name: ramp_rail, type: box, size: [1.62, 0.03, 0.03], pose: {xyz: [3.39, 3.13, 0.505], rpy_deg: [0, -5.5, 0]}, material: railing_metal}

  # ---- pictures on the walls (thin boxes whose faces show the whole image) ----
  - {name: poster_west, type: box, size: [0.8, 0.006, 0.6], pose: {xyz: [0.003, 2.4, 0.55], yaw_deg: 90}, material: poster_lab}
  - {name: poster_north, type: box, size: [0.6, 0.006, 0.45], pose: {xyz: [1.0, 3.997, 0.45]}, material: poster_stairs}
  - {name: poster_hallway, type: box, size: [0.8, 0.006, 0.6], pose: {xyz: [2.6, 0.003, 0.4]}, material: poster_lab}
