#!/bin/sh
# Runs every fuzz target in turn at the lowest priority, one job each, for SECONDS (default
# 600) seconds, after seeding the corpora. Crash inputs land in fuzz/artifacts/TARGET/; the
# log of each run in fuzz/logs/TARGET.log (its last "#N DONE ... exec/s" line has the rate).
# Usage: fuzz/run_all.sh [SECONDS] [TARGET...]
set -u
here=$(cd "$(dirname "$0")" && pwd)
seconds=${1:-600}
[ $# -gt 0 ] && shift
targets=${*:-"gltf_import bvh_import project_parse pose_parse gltf_export fbx_import"}
"$here/seed.sh"
mkdir -p "$here/logs"
cd "$here" || exit 1
for t in $targets; do
  mkdir -p "artifacts/$t"
  # FBX seeds are up to ~100 KB (the Blender file); the text formats fit in 64 KB.
  case $t in fbx_import) max_len=262144 ;; *) max_len=65536 ;; esac
  nice -n 19 cargo +nightly fuzz run -O "$t" "corpus/$t" -- \
    -max_total_time="$seconds" -jobs=1 -fork=1 -ignore_crashes=1 -ignore_ooms=1 \
    -ignore_timeouts=1 -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
    -artifact_prefix="artifacts/$t/" >"logs/$t.log" 2>&1
  echo "$t: $(grep -c 'Test unit written\|==ERROR\|panicked' "logs/$t.log") crash reports; $(tail -n 3 "logs/$t.log" | tr '\n' ' ')"
done
