# The default hunt with vessel 2 a real boat (docs/bridges.md): real time, the map tied to
# WGS84 (its (0, 0) in open water off Marseille), vessel 2 `source: external`, so the world
# takes its state from usv/vessel_report (usv_gpsd_bridge) instead of simulating it. Played
# with the boat in a box by deploy/boat_in_a_box.sh and tests/system/gpsd_*.sh.
name: boat_in_a_box
seed: 7

map:
  bounds: {min: [-450, -450], max: [450, 450]}
  expansion_coefficient: 1.5       # E of Eq. 4: planning shapes are 2.5 times the islands
  safety_margin_m: 3.0             # plus this around every expanded shape
  origin: {lat_deg: 43.25, lon_deg: 5.30}   # WGS84 of (0, 0); x east, y north (GeographicLib LocalCartesian)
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
  - {id: 2, start: [30, -330], heading_deg: 90, source: external}   # the boat: where it is shown until its first report
  - {id: 3, start: [130, -300], heading_deg: 90}

target:
  start: [-400, 320]
  heading_deg: 0
  speed_mps: 10.0                  # v_goal of Table 1
  limits: {max_yaw_rate_radps: 0.7, length_m: 6.0, beam_m: 2.5}
  behaviour: route
  route: [[100, 320], [320, 180], [360, -100], [200, -330], [-60, -360]]

simulation:
  mode: realtime                   # a real boat moves on the wall clock
  step_s: 0.05
  time_limit_s: 240

hunt:
  strategy: paper                  # U-shaped ambush, encircling and capture circles, blocking
  u_array: {a_m: 20, b_m: 190, eta: 8, lambda_m: 50}   # a, b of Table 1
  # Rv and Rc default from Eq. 18 (docs/paper-mapping.md): 61.5 m and 36.9 m here.
  capture_tolerance_m: 15
  capture_hold_s: 3

external:
  stale_after_s: 2.0               # no valid report for 2 s: vessel 2 is stale
  lost_after_s: 5.0                # ... for 5 s: lost, its slot re-assigned
