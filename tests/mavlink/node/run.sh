#!/usr/bin/env bash
# ctest's mavlink_node and mavlink_node_endpoint: run.sh SCRIPT.js TOOL runs one of this folder's
# node-mavlink checks. `bash scripts/setup.sh` installs Node.js and runs `npm ci` here.
set -euo pipefail
if ! command -v node >/dev/null; then
  echo "mavlink_node: node is not installed: run bash scripts/setup.sh" >&2
  exit 1
fi
script=$1
shift
exec node "$(dirname "$0")/$script" "$@"
