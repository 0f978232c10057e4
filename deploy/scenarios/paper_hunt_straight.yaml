# Sec. 5.3, Fig. 21-22: 3 USVs hunt a target that runs its own straight course without
# reacting. The U-shaped array forms ahead of it, then the circles close.
name: paper_hunt_straight
seed: 21

map:
  bounds: {min: [-450, -450], max: [450, 450]}
  expansion_coefficient: 1.5
  safety_margin_m: 3.0
  obstacles:
    - {name: north_island, polygon: [[-60, 250], [-10, 230], [30, 260], [10, 310], [-50, 305]]}
    - {name: east_reef, polygon: [[250, 160], [310, 150], [320, 180], [260, 195]]}
    - {name: south_rock, circle: {centre: [60, -260], radius_m: 18}}
    - {name: southwest_isle, polygon: [[-250, -320], [-200, -340], [-180, -290], [-220, -265]]}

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
  - {id: 1, start: [-150, -380], heading_deg: 60}
  - {id: 2, start: [-60, -400], heading_deg: 80}
  - {id: 3, start: [40, -390], heading_deg: 100}

target:
  start: [-380, 60]
  heading_deg: 0
  speed_mps: 10.0
  limits: {max_yaw_rate_radps: 0.7}
  behaviour: route
  route: [[420, 60]]

simulation:
  mode: lockstep
  step_s: 0.05
  time_limit_s: 180

hunt:
  strategy: paper
