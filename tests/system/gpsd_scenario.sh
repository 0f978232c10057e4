# Shared by the gpsd_* system tests: deploy/scenarios/boat_in_a_box.yaml (the default hunt
# in real time, vessel 2 a real boat on a map tied to WGS84), and the chain's ports, all
# on 127.0.0.1 inside the test's namespace.
gpsd_origin="43.25,5.30"   # the scenario's map.origin
gpsd_port=29470            # gpsd
orders_port=29480          # the boat box's autopilot line (NMEA over UDP)

make_gpsd_scenario() {  # make_gpsd_scenario DEST TIME_LIMIT_S [PYTHON_EDIT of the dict s]
  scenario_variant "$source_dir/deploy/scenarios/boat_in_a_box.yaml" "$1" "
s['simulation']['time_limit_s'] = $2
${3:-}
"
}
