# Harder variant of paper_hunt_escape.yaml (issue 13): ten islands instead of five.
# Sec. 5.3, Fig. 24-25: 3 USVs hunt a target that escapes: it heads for the nearest map
# boundary and turns away from any USV within its detection range. Table 1's values made
# consistent as in default.yaml (R = u / r = 15 m). The water is 1.6 km across so that the
# target, fleeing at 10 m/s from the centre, needs 80 s to reach the boundary.
name: paper_hunt_escape_islands10
seed: 24

map:
  bounds: {min: [-800, -800], max: [800, 800]}
  expansion_coefficient: 1.5
  safety_margin_m: 3.0
  obstacles:
    - {name: north_island, polygon: [[-60, 250], [-10, 230], [30, 260], [10, 310], [-50, 305]]}
    - {name: west_island, polygon: [[-300, -40], [-250, -60], [-225, -10], [-260, 30], [-305, 10]]}
    - {name: east_reef, polygon: [[250, 160], [310, 150], [320, 180], [260, 195]]}
    - {name: south_rock, circle: {centre: [60, -260], radius_m: 18}}
    - {name: southwest_isle, polygon: [[-250, -320], [-200, -340], [-180, -290], [-220, -265]]}
    - {name: northeast_isle, polygon: [[180, 380], [230, 360], [250, 410], [200, 430]]}
    - {name: east_rock, circle: {centre: [420, -60], radius_m: 22}}
    - {name: northwest_reef, polygon: [[-420, 300], [-360, 290], [-350, 320], [-410, 335]]}
    - {name: south_isle, polygon: [[-80, -520], [-20, -540], [10, -490], [-50, -470]]}
    - {name: west_rock, circle: {centre: [-480, -200], radius_m: 20}}

planner:
  method: proposed
  resolution_m: 2.0
  turning_radius_m: 15.0
  smoothing_square_half_side_m: 30.0

vessel_model:
  max_surge_mps: 15.0
  max_yaw_rate_radps: 1.0
  cruise_speed_mps: 15.0

vessels:
  - {id: 1, start: [150, -250], heading_deg: 60}
  - {id: 2, start: [-150, -220], heading_deg: 40}
  - {id: 3, start: [40, -330], heading_deg: 80}

target:
  start: [0, 0]
  heading_deg: 0
  speed_mps: 10.0
  limits: {max_yaw_rate_radps: 0.7}
  behaviour: escape
  detection_range_m: 80

simulation:
  mode: lockstep
  step_s: 0.05
  time_limit_s: 240

hunt:
  strategy: paper
  u_array: {a_m: 20, b_m: 190, eta: 8, lambda_m: 50}
