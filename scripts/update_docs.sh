#!/usr/bin/env bash
# Regenerates the tables generated from the code (tests check both): the parameter table in
# docs/configuration.md and the metric tables in docs/metrics.md.
set -euo pipefail
cd "$(dirname "$0")/.."
# replace PATH START END TEXT: the doc's text from START up to END becomes TEXT.
replace() {
  python3 - "$@" <<'PY'
import sys
path, start_mark, end_mark, text = sys.argv[1:]
doc = open(path).read()
start = doc.index(start_mark)
end = doc.index(end_mark)
open(path, "w").write(doc[:start] + text + "\n" + doc[end:])
PY
}
replace docs/configuration.md "| section |" $'\nChecks across keys' "$(build/bin/airpilot config --markdown)"
replace docs/metrics.md "| JSON name |" $'\nA leg is reported' "$(build/bin/airpilot metrics)"
