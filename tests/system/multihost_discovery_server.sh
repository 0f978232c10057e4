#!/usr/bin/env bash
# multihost.sh through a discovery server: fast-discovery-server in namespace usvA, every
# process on discovery_server.xml adapted to the veth addresses.
MULTIHOST_DISCOVERY=server source "$(dirname "$0")/multihost.sh"
