#!/usr/bin/env bash
# The main job, out of the box: install what is missing, build, and write the full review report of
# the bundled Chapter 8 demonstration (pick and place the receptacle, then insert the peg) to
# out/chapter8/report/index.html.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh" release pbd >/dev/null
pbd="$root/build/release/app/pbd"
out="$root/out/chapter8"
mkdir -p "$out"
"$pbd" analyze "$root/assets/recordings/chapter8_peg_insertion.json" -o "$out/session.json" --overwrite \
  --robot parallel_jaw_gripper
"$pbd" review "$out/session.json" -o "$out/report"
echo "open $out/report/index.html"
