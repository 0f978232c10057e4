# The default hunt on a chart: the same 3 USVs, target route and islands as default.yaml,
# but the map is tied to the Earth (map.origin) and its islands come from a GeoJSON file of
# (lon, lat) polygons (archipelago_islands.geojson: default.yaml's islands converted with
# GeographicLib's CartConvert, its two round rocks as 16-gons around the circles). The hunt
# goes through the paper's phases to a capture like default.yaml's.
name: archipelago
seed: 7

map:
  bounds: {min: [-450, -450], max: [450, 450]}
  expansion_coefficient: 1.5       # E of Eq. 4: planning shapes are 2.5 times the islands
  safety_margin_m: 3.0             # plus this around every expanded shape
  # The local frame (x east, y north, m) is GeographicLib's LocalCartesian plane at this
  # WGS84 point, in the Stockholm archipelago; the islands are (lon, lat) polygons of a
  # GeoJSON FeatureCollection, as a GIS tool draws them (docs/scenario.md, "Geodetic maps").
  origin: {lat_deg: 59.3300, lon_deg: 18.9000}
  obstacles_geojson: archipelago_islands.geojson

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
