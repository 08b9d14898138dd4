#!/usr/bin/env bash
# shadelab against the minimal wgpu program of ../shared/peers on the peer's sphere: runs the peers' compare
# script and writes its table as docs/peer/ratios.md, which the README includes. Run from the repository root
# after `cargo build --release`; ROUNDS and FRAMES as the script takes them (default 5 and 60).
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
rounds="${1:-5}"
frames="${2:-60}"
script="$(realpath ../shared/peers/compare/run.sh)"
revision="$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
table="$("$script" "$bin" "$rounds" "$frames")"
{
    echo "\`docs/peer/make.sh\`: the peer's sphere at 1280 × 720, $rounds alternating rounds of $frames frames,"
    echo "shadelab at revision $revision; medians in ms, the ratio of the two medians."
    echo
    echo "| pair | segments | wgpu ms | shadelab ms | shadelab / wgpu |"
    echo "|---|---|---|---|---|"
    echo "$table" | awk 'NR > 1 && NF == 5 { printf "| %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5 }'
} > docs/peer/ratios.md
cat docs/peer/ratios.md

# The same image: each program's render of the sphere, compared (docs/peer/README.md includes the table).
peer="${PEER_TARGET:-$HOME/.cache/shadelab-peer-target}/release/wgpu-blinn"
scene="$(realpath ../shared/peers/compare/peer-sphere.toml)"
row() { # label, peer shader, shadelab interpolation, map
    "$peer" --shader "$2" --segments 64 --size 1280x720 --out "docs/peer/wgpu-$2.png" >/dev/null
    "$bin" render --scene "$scene" --interp "$3" --reflect blinn-phong --size 1280x720 \
        --out "docs/peer/shadelab-$3-blinn-phong.png" >/dev/null
    "$bin" compare "docs/peer/wgpu-$2.png" "docs/peer/shadelab-$3-blinn-phong.png" --map "docs/peer/$4" --json |
        python3 -c '
import json, sys
a = json.load(sys.stdin)["all"]
psnr = "inf" if a["psnr"] is None else "%.1f" % a["psnr"]
print("| %s | %.6f | %s | %.4f | %.6f |" % (sys.argv[1], a["rmse"], psnr, a["max_abs"], a["flip"]))' "$1"
}
{
    echo "\`docs/peer/make.sh\`, shadelab at revision $revision: each pair rendered by both programs and compared"
    echo "(\`shadelab compare\`, measured as the 8-bit PNGs both write)."
    echo
    echo "| pair | RMSE | PSNR dB | largest difference | FLIP |"
    echo "|---|---|---|---|---|"
    row "per pixel: \`blinn-pixel\` and \`phong/blinn-phong\`" blinn-pixel phong flip-map.png
    row "per vertex: \`blinn-vertex\` and \`gouraud/blinn-phong\`" blinn-vertex gouraud flip-map-vertex.png
} > docs/peer/same-image.md
cat docs/peer/same-image.md
