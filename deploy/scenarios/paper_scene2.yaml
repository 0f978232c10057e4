# Scene 2 of the paper (Sec. 5.2, Figures 17-18, Tables 2-3).
# Rebuilt by hand to resemble Figures 17-18 of Chen et al. (Sensors 2023): the paper
# gives the layouts only as pictures. True island shapes below; the planner avoids their
# Eq. 4 expansion (2.5 times the size about each centroid, E = 1.5) plus a 2 m safety
# margin. Queries (Sec. 5.2, Table 3),
# all in free water: (181, -419) -> (-84, 103); (-94, -27) -> (347, -451);
# (400, 400) -> (-400, -400); (400, -400) -> (-400, 400). The bounds are +-460 m so
# that (347, -451) lies inside the map.
name: paper_scene2
seed: 1

map:
  bounds: {min: [-460, -460], max: [460, 460]}   # m, x east, y north
  expansion_coefficient: 1.5
  safety_margin_m: 2.0
  obstacles:
    - {name: north_isle, polygon: [[21, 334], [1, 374], [-41, 374], [-78, 365], [-87, 329], [-88, 293], [-60, 261], [-20, 272], [13, 293]]}
    - {name: west_isle, polygon: [[-293, 112], [-323, 129], [-359, 125], [-366, 90], [-353, 59], [-318, 49], [-298, 78]]}
    - {name: southwest_isle, polygon: [[-178, -242], [-204, -209], [-242, -186], [-278, -214], [-283, -253], [-274, -294], [-231, -300], [-193, -283]]}
    - {name: central_isle, polygon: [[74, -29], [47, -11], [12, -14], [8, -50], [34, -67], [66, -64]]}
    - {name: east_isle, polygon: [[322, 160], [299, 194], [260, 213], [231, 180], [236, 143], [260, 109], [302, 122]]}
    - {name: south_reef, polygon: [[173, -264], [143, -260], [122, -284], [147, -303], [174, -296]]}
    - {name: southeast_isle, polygon: [[425, -180], [390, -160], [351, -169], [351, -211], [381, -236], [423, -224]]}
    - {name: strait_isle, polygon: [[247, 28], [217, 23], [207, -6], [233, -18], [257, -3]]}
    - {name: se_islet, polygon: [[323, -85], [294, -73], [276, -99], [307, -113]]}
    - {name: mid_west_isle, polygon: [[-190, -15], [-217, -5], [-245, -18], [-236, -46], [-213, -61], [-187, -45]]}
    - {name: northwest_isle, polygon: [[-343, 319], [-376, 318], [-393, 287], [-363, 272], [-336, 286]]}
    - {name: south_isle, polygon: [[317, -327], [295, -310], [269, -322], [278, -347], [304, -353]]}
    - {name: rock_a, circle: {centre: [-150, 112], radius_m: 12}}
    - {name: rock_b, circle: {centre: [-230, 360], radius_m: 14}}
    - {name: rock_c, circle: {centre: [128, 232], radius_m: 14}}
    - {name: rock_d, circle: {centre: [300, 396], radius_m: 16}}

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
  - {id: 1, start: [181, -419], heading_deg: 90}
  - {id: 2, start: [-94, -27], heading_deg: -45}
  - {id: 3, start: [400, -400], heading_deg: 135}

target:
  start: [-84, 103]
  heading_deg: -60
  speed_mps: 10.0
  limits: {max_yaw_rate_radps: 0.7, length_m: 6.0, beam_m: 2.5}
  behaviour: route
  route: [[347, -451], [400, 400], [-400, -400]]

simulation:
  mode: lockstep
  step_s: 0.05
  time_limit_s: 300
