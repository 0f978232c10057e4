# The default hunt with vessel 2 a real boat (docs/bridges.md): real time, the map tied to
# WGS84 (its (0, 0) in open water off Marseille), vessel 2 `source: external`, so the world
# takes its state from usv/vessel_report (usv_gpsd_bridge) instead of simulating it. Played
# with the boat in a box by deploy/boat_in_a_box.sh and tests/system/gpsd_*.sh.
