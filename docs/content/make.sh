#!/usr/bin/env bash
# The contact sheet (docs/content.md): every model file in ../shared/content (files other tools wrote: glTF,
# GLB, PLY; sources and licences in its README.md), opened as a user opens it — `shadelab render --scene FILE` —
# under the model it declares (glTF's own for a glTF file, Blinn-Phong for the rest) and under each of the
# lecture's models, with the notices each open printed, and the exact reference of the declared model beside it
# with its FLIP against the render (`shadelab compare`). Run from the repository root after
# `cargo build --release` (SHADELAB names another binary; the first argument another content folder). About a
# minute on 2 cores.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
content="$(realpath "${1:-../shared/content}")"
out="$(realpath docs/content)"
size=240x180
models=(lambert phong blinn-phong cook-torrance schlick)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -f "$out"/*.png
# The FLIP of a compare's parts: the largest part's, and the worst part's where that is another.
cat > "$work/parts.py" <<'PY'
import json, sys
parts = [o for o in json.load(sys.stdin)["objects"] if o["all"]["pixels"] > 0]
big = max(parts, key=lambda o: o["all"]["pixels"])
worst = max(parts, key=lambda o: o["all"]["flip"])
text = "%.3f over its largest part (%s)" % (big["all"]["flip"], big["name"])
if worst is not big:
    text += ", %.3f over its worst (%s)" % (worst["all"]["flip"], worst["name"])
print(text)
PY
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p')
md="$out/../content.md"
{
  echo "# Files made elsewhere, as shadelab opens them"
  echo
  echo "Every model file in \`../shared/content/\` (see its README for the source and licence of each: Cesium's"
  echo "glTF samples, CC BY 4.0; three.js and trimesh PLYs, MIT), opened as \`shadelab render --scene FILE\` opens it —"
  echo "framed, lit as the file says (its own lights where it has some, the default scene's otherwise) — first under the"
  echo "reflection model it declares (glTF's own for a glTF file; Blinn-Phong for a file that declares none), beside the"
  echo "exact reference of that model (\`shadelab reference\`, one ray per pixel) and the FLIP between the two"
  echo "(\`shadelab compare --scene\`, each part over its own pixels), then under each of the lecture's models, which draw a physically"
  echo "described material through the matched parameters (docs/models.md). The notices are what each open printed."
  echo "At this size textures are minified: most of a textured part's FLIP is the rasteriser's mipmaps against the"
  echo "reference's one unfiltered sample per pixel (aliasing; docs/live/zoom.md), as it falls when the image grows."
  echo "Written by \`docs/content/make.sh\` on $device, ${size}."
} > "$md"
find "$content" -type f \( -iname '*.gltf' -o -iname '*.glb' -o -iname '*.ply' -o -iname '*.obj' -o -iname '*.stl' \) |
  sort | while read -r file; do
  name=$(basename "$file")
  stem=$(echo "${name%.*}" | tr -c 'A-Za-z0-9_\n-' '_')
  log="$work/$stem.log"
  "$bin" render --scene "$file" --size "$size" --out "$out/$stem-declared.png" > /dev/null 2> "$log"
  # The model it declares: the one its default output file is named after.
  declared=$(cd "$work" && "$bin" render --scene "$file" --size 8x6 2> /dev/null | sed -n 's/^.*-phong-\(.*\)\.png$/\1/p')
  "$bin" reference --scene "$file" --size "$size" --out "$out/$stem-reference.png" > /dev/null 2>> "$work/ref.log"
  # FLIP over each part's own pixels (not diluted by the background): the largest part's and the worst part's.
  flip=$("$bin" compare "$out/$stem-reference.png" "$out/$stem-declared.png" --scene "$file" --json 2> /dev/null |
    python3 "$work/parts.py")
  for m in "${models[@]}"; do
    "$bin" render --scene "$file" --reflect "$m" --size "$size" --out "$out/$stem-$m.png" > /dev/null 2>> "$work/$stem.other.log"
  done
  # The summary line without the hints in parentheses at its end.
  summary=$(grep -m1 ' triangles in ' "$log" | sed 's/ ([^()]*)$//')
  {
    echo
    echo "## $name"
    echo
    echo "$summary."
    echo
    notices=$(grep -E '^  - ' "$log" | sed "s|$content/||g" || true)
    if [ -n "$notices" ]; then
      echo "Notices:"
      echo
      echo "$notices"
    else
      echo "No notices."
    fi
    echo
    echo "Declared model: \`$declared\`. FLIP of the render against the exact reference, each part over its own pixels:"
    echo "$flip."
    echo
    echo "| $declared (declared) | exact reference | lambert | phong | blinn-phong | cook-torrance | schlick |"
    echo "|---|---|---|---|---|---|---|"
    row="| ![$name, declared](content/$stem-declared.png) | ![$name, reference](content/$stem-reference.png)"
    for m in "${models[@]}"; do row="$row | ![$name, $m](content/$stem-$m.png)"; done
    echo "$row |"
  } >> "$md"
done
echo "wrote $md"
