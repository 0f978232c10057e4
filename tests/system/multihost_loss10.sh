#!/usr/bin/env bash
# multihost.sh with 10 % of the UDP datagrams on each veth dropped at random: the lock-step
# run must be byte-identical to a run without loss, only slower.
MULTIHOST_LOSS_PERCENT=10 MULTIHOST_TIME_LIMIT_S=10 source "$(dirname "$0")/multihost.sh"
