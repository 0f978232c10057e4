#!/usr/bin/env bash
# experiment.sh --scenario FILE --trials K --strategies paper,approaching,apf --out DIR [--seed S] [--usvs N]
# K seeded trials per strategy, each a real multi-process lock-step run; see --help.
exec python3 "$(dirname "${BASH_SOURCE[0]}")/experiment.py" "$@"
