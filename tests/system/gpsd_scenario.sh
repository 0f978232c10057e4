# Shared by the gpsd_* system tests: the default hunt in real time with vessel 2 a real boat
# (source: external) on a map tied to WGS84, and the 127.0.0.1 ports of the chain.
gpsd_origin="43.25,5.30"   # open water off Marseille: the map's (0, 0)
gpsd_port=29470            # gpsd, 127.0.0.1 inside the test's namespace
orders_port=29480          # the boat box's autopilot line (NMEA over UDP)

make_gpsd_scenario() {  # make_gpsd_scenario DEST TIME_LIMIT_S [PYTHON_EDIT]
  scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$1" "
s['simulation']['mode'] = 'realtime'
s['simulation']['time_limit_s'] = $2
s['map']['origin'] = {'lat_deg': 43.25, 'lon_deg': 5.30}
for v in s['vessels']:
    if v['id'] == 2: v['source'] = 'external'
s['external'] = {'stale_after_s': 2.0, 'lost_after_s': 5.0}
${3:-}
"
}
