#!/bin/sh
# Seeds fuzz/corpus/TARGET/ from the real files in ../shared/data (relative to the repository
# root, never committed) and the project files in assets/. Run from anywhere; idempotent.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
data="$root/../shared/data"
corpus="$here/corpus"
mkdir -p "$corpus/gltf_import" "$corpus/gltf_export" "$corpus/fbx_import" "$corpus/bvh_import" "$corpus/project_parse" "$corpus/pose_parse"
for f in "$data"/gltf/*.gltf "$data"/gltf/*.glb "$root"/tests/fuzz_regressions/*.gltf "$root"/tests/fuzz_regressions/*.glb; do
  [ -f "$f" ] || continue
  cp "$f" "$corpus/gltf_import/"
  cp "$f" "$corpus/gltf_export/"
done
for f in "$data"/bvh/*.bvh "$root"/tests/fuzz_regressions/*.bvh; do
  [ -f "$f" ] && cp "$f" "$corpus/bvh_import/"
done
for f in "$data"/fbx/*.fbx "$root"/tests/fuzz_regressions/*.fbx; do
  [ -f "$f" ] && cp "$f" "$corpus/fbx_import/"
done
for f in "$root"/assets/*.ossa "$root"/tests/fuzz_regressions/*.ossa; do
  [ -f "$f" ] && cp "$f" "$corpus/project_parse/"
done
printf '{"dofs": {"hip.tx": 0.5, "spine.x": 0.3, "hip.y": 1.0}}' > "$corpus/pose_parse/simple.json"
printf '{"dofs": {}}' > "$corpus/pose_parse/empty.json"
for f in "$root"/tests/fuzz_regressions/*.pose.json; do
  [ -f "$f" ] && cp "$f" "$corpus/pose_parse/"
done
echo "seeded $(find "$corpus" -type f | wc -l) files under $corpus"
