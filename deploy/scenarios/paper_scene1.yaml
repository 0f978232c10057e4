# Scene 1 of the paper (Sec. 5.1, Figures 15-16).
# Rebuilt by hand to resemble Figures 15-16 of Chen et al. (Sensors 2023): the paper
# gives the layouts only as pictures. True island shapes below; the planner avoids their
# Eq. 4 expansion (2.5 times the size about each centroid, E = 1.5) plus a 2 m safety
# margin. Query (Sec. 5.1): start
# (-55, -284), end (291, -49), both in free water.
name: paper_scene1
seed: 1

map:
  bounds: {min: [-450, -450], max: [450, 450]}   # m, x east, y north
  expansion_coefficient: 1.5
  safety_margin_m: 2.0
  obstacles:
    - {name: centre_isle, polygon: [[152, -156], [125, -134], [90, -130], [74, -162], [88, -190], [115, -208], [149, -193]]}
    - {name: mid_isle, polygon: [[79, 56], [51, 59], [27, 42], [38, 14], [65, 11], [86, 27]]}
    - {name: south_isle, polygon: [[248, -333], [220, -307], [183, -318], [193, -355], [227, -365]]}
    - {name: west_isle, polygon: [[-212, -128], [-245, -111], [-285, -113], [-294, -152], [-274, -181], [-239, -196], [-211, -167]]}
    - {name: north_isle, polygon: [[-46, 214], [-67, 251], [-104, 276], [-139, 249], [-160, 214], [-146, 172], [-104, 160], [-70, 180]]}
    - {name: northeast_isle, polygon: [[299, 334], [259, 352], [221, 328], [243, 287], [287, 289]]}
    - {name: east_bank, polygon: [[346, 154], [313, 149], [292, 120], [316, 95], [349, 93], [367, 124]]}
    - {name: rock_a, circle: {centre: [-36, -168], radius_m: 12}}
    - {name: rock_b, circle: {centre: [214, -104], radius_m: 13}}
    - {name: rock_c, circle: {centre: [372, -238], radius_m: 15}}
    - {name: rock_d, circle: {centre: [-300, 330], radius_m: 16}}
    - {name: rock_e, circle: {centre: [-160, -380], radius_m: 12}}

planner:
  method: proposed
  heuristic: euclidean
  resolution_m: 1.0
  turning_radius_m: 15.0            # u / r_max = 15 m/s / 1 rad/s (Table 1, made consistent)
  smoothing_square_half_side_m: 6.0 # Rs of Table 1
  budget_ms: 250
  sample_spacing_m: 0.5

vessel_model:
  max_surge_mps: 15.0
  max_yaw_rate_radps: 1.0
  cruise_speed_mps: 15.0
  length_m: 6.0
  beam_m: 2.5

vessels:
  - {id: 1, start: [-55, -284], heading_deg: 30}
  - {id: 2, start: [-120, -330], heading_deg: 45}
  - {id: 3, start: [0, -380], heading_deg: 60}

target:
  start: [291, -49]
  heading_deg: 150
  speed_mps: 10.0
  limits: {max_yaw_rate_radps: 0.7, length_m: 6.0, beam_m: 2.5}
  behaviour: route
  route: [[-55, -284], [291, -49]]

simulation:
  mode: lockstep
  step_s: 0.05
  time_limit_s: 300
