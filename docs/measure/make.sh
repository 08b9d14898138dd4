#!/usr/bin/env bash
# The example of measuring (docs/studies.md) in float and in 8-bit: the Stanford bunny (assets/scenes/bunny.toml)
# rendered as EXR and PNG, compared with the exact reference both ways. Run from the repository root after `cargo build --release`; writes
# docs/measure/example.md, which docs/studies.md includes.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
out="$(realpath docs/measure)"
scene="$(realpath assets/scenes/bunny.toml)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin" reference --scene "$scene" --size 800x600 --out truth.exr >/dev/null 2>&1
"$bin" render --scene "$scene" --size 800x600 --out render.exr >/dev/null
"$bin" render --scene "$scene" --size 800x600 --out render.png >/dev/null
row() { # label, then compare's arguments
    local label="$1"
    shift
    "$bin" compare "$@" --scene "$scene" --json 2>/dev/null | python3 -c '
import json, sys
r = json.load(sys.stdin)
bunny = next(o for o in r["objects"] if o["name"] == "bunny")["all"]
a, f = r["all"], r["floor"]
print("| %s | %s | %.6f | %.6f | %.6f | %.6f |" % (sys.argv[1], r["measure"], a["rmse"], a["flip"], bunny["flip"], f["rmse"]))' "$label"
}
{
    echo "The Stanford bunny (\`assets/scenes/bunny.toml\`) at 800 × 600, phong/blinn-phong, against its exact"
    echo "reference (one sample per pixel), by \`docs/measure/make.sh\`:"
    echo
    echo "| images compared | measured | RMSE | FLIP | FLIP of the bunny | 8-bit floor (RMSE) |"
    echo "|---|---|---|---|---|---|"
    row "reference EXR vs render EXR" truth.exr render.exr
    row "reference EXR vs render PNG" truth.exr render.png --measure float
    row "reference EXR vs render PNG" truth.exr render.png
} > "$out/example.md"
