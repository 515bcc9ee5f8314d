# The small insect hotel of the published sensor-noise experiment (spec §1, §9):
# five parts, two hotel types that share parts 0, 2 and 3.
hotel:
  parts:
    - {name: green,   colour: [0.20, 0.85, 0.20], role: left_wall}
    - {name: blue,    colour: [0.15, 0.30, 0.90], role: back_wall}
    - {name: magenta, colour: [0.90, 0.10, 0.75], role: roof}
    - {name: purple,  colour: [0.45, 0.15, 0.65], role: floor}
    - {name: red,     colour: [0.90, 0.10, 0.10], role: back_wall}
  types:
    A: [green, blue, magenta, purple]
    B: [green, magenta, purple, red]
  model:
    profile: ecmr2025
    accuracy: 0.85
    expertise: 0.9
    pause: 0.25
    bring_success: 1.0

# A compact workshop for the small hotel: same arrangement as workshop.yaml, with
# five parts, a rack 4.5 m from the inventory table and three roles.
room:
  size: [8.0, 5.0]
  walls: {height: 1.0, thickness: 0.1}

tables:
  workspace: {pose: {x: -2.6, y: -1.6}, size: [0.9, 0.6], height: 0.75}
  inventory: {pose: {x: -1.4, y: -1.6}, size: [1.2, 0.7], height: 0.75}

slots:
  left_wall: {x: -0.25, y: -0.1}
  floor:     {x: 0.0,   y: -0.1}
  back_wall: {x: 0.0,   y: 0.12}
  roof:      {x: 0.25,  y: 0.12}

storage:
  pose: {x: 1.5, y: 2.0}
  size: [1.5, 0.6]
  height: 0.45
  boxes:
    - {part: green,   pose: {x: -0.5,  y: -0.1, yaw: 1.5708}}
    - {part: blue,    pose: {x: -0.25, y: -0.1, yaw: 1.5708}}
    - {part: magenta, pose: {x: 0.0,   y: -0.1, yaw: 1.5708}}
    - {part: purple,  pose: {x: 0.25,  y: -0.1, yaw: 1.5708}}
    - {part: red,     pose: {x: 0.5,   y: -0.1, yaw: 1.5708}}

inventory:
  parts: [green, magenta, purple]

cameras:
  - {name: inventory, position: [-1.4, -1.6, 2.2], target: [-1.4, -1.6, 0.75], up: [0, 1, 0]}
  - {name: workspace, position: [-2.6, -1.6, 1.9], target: [-2.6, -1.6, 0.75], up: [0, 1, 0]}

robot:
  model: mobile_panda
  start: {x: 0.0, y: 0.0}
  footprint: [0.64, 0.48]

worker:
  pose: {x: -2.0, y: -2.2, yaw: 1.5708}

simulation:
  seed: 0
