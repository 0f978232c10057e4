#!/usr/bin/env bash
# multihost.sh in real time with 10 % of the UDP datagrams on each veth dropped at random:
# the world does not wait, so the run is not compared byte for byte; no vessel may be lost.
MULTIHOST_MODE=realtime MULTIHOST_LOSS_PERCENT=10 MULTIHOST_TIME_LIMIT_S=15 source "$(dirname "$0")/multihost.sh"
