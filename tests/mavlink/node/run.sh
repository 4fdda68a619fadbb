#!/usr/bin/env bash
# ctest's mavlink_node: the codec against node-mavlink (check_codec.js). `bash scripts/setup.sh`
# installs Node.js and runs `npm ci` here.
set -euo pipefail
if ! command -v node >/dev/null; then
  echo "mavlink_node: node is not installed: run bash scripts/setup.sh" >&2
  exit 1
fi
exec node "$(dirname "$0")/check_codec.js" "$@"
