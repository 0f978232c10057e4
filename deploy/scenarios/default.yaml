# The default hunt: 3 USVs hunt, with the paper's method, a target that follows its route
# among islands. The target runs east along the north of the map, the USVs come up from the
# south: its predicted path stays inside the map long enough for the U-shaped ambush to be
# laid on it, so the hunt goes through the paper's phases (pre-form with the U array until
# the target meets the USVs at about 40 s, encircle, capture at about 62 s).
# Values from Table 1 of the paper, made consistent (docs/paper-mapping.md):
#   u = 15 m/s and r = 1 rad/s give a minimum turning radius u / r = 15 m (not 3 m),
#   so the planner's arcs use 15 m and the smoothing square Rs is 2 R = 30 m.
name: default
seed: 7

map:
  bounds: {min: [-450, -450], max: [450, 450]}
  expansion_coefficient: 1.5       # E of Eq. 4: planning shapes are 2.5 times the islands
  safety_margin_m: 3.0             # plus this around every expanded shape
  obstacles:
    - {name: north_island, polygon: [[-60, 170], [-10, 150], [30, 180], [10, 230], [-50, 225]]}
    - {name: west_island, polygon: [[-280, -40], [-230, -60], [-205, -10], [-240, 30], [-285, 10]]}
    - {name: east_reef, polygon: [[200, 60], [260, 50], [270, 80], [210, 95]]}
    - {name: south_rock, circle: {centre: [40, -190], radius_m: 18}}
    - {name: southwest_isle, polygon: [[-230, -300], [-180, -320], [-160, -270], [-200, -245]]}
    - {name: mid_rock, circle: {centre: [-90, -60], radius_m: 12}}

planner:
  method: proposed
  resolution_m: 2.0
  turning_radius_m: 15.0
  smoothing_square_half_side_m: 30.0
  budget_ms: 250

vessel_model:
  max_surge_mps: 15.0              # u of Table 1
  max_yaw_rate_radps: 1.0          # r of Table 1
  cruise_speed_mps: 15.0
  length_m: 6.0
  beam_m: 2.5

vessels:
  - {id: 1, start: [-70, -330], heading_deg: 90}
  - {id: 2, start: [30, -330], heading_deg: 90}
  - {id: 3, start: [130, -300], heading_deg: 90}

target:
  start: [-400, 320]
  heading_deg: 0
  speed_mps: 10.0                  # v_goal of Table 1
  limits: {max_yaw_rate_radps: 0.7, length_m: 6.0, beam_m: 2.5}
  behaviour: route
  route: [[100, 320], [320, 180], [360, -100], [200, -330], [-60, -360]]

simulation:
  mode: lockstep
  step_s: 0.05
  time_limit_s: 240

hunt:
  strategy: paper                  # U-shaped ambush, encircling and capture circles, blocking
  u_array: {a_m: 20, b_m: 190, eta: 8, lambda_m: 50}   # a, b of Table 1
  # Rv and Rc default from Eq. 18 (docs/paper-mapping.md): 61.5 m and 36.9 m here.
  capture_tolerance_m: 15
  capture_hold_s: 3
