#!/usr/bin/env bash
# shadelab against the minimal wgpu program of ../shared/peers on the peer's sphere, like for like: both through
# an sRGB attachment's encode (shadelab's `--encode driver`), with shadelab's exact encode beside it as its own
# column and its cost over the driver's. Rounds alternate between the two programs (the peer, then one shadelab
# bench that times both encodes round-robin, frame by frame), at 64 and 512 segments, 1280 x 720. Writes
# docs/peer/ratios.md, which docs/benchmarks.md includes, and docs/peer/same-image.md (each pair rendered by both and
# compared). Run from the repository root after `cargo build --release` (SHADELAB names another binary); the
# peer builds once into $PEER_TARGET (../shared/peers/compare/run.sh's place). ROUNDS (default 5) and FRAMES
# (60) as arguments. Takes about five minutes on 2 cores.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
rounds="${1:-5}"
frames="${2:-60}"
revision="$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
export PEER_TARGET="${PEER_TARGET:-$HOME/.cache/shadelab-peer-target}"
peer="$PEER_TARGET/release/wgpu-blinn"
[ -x "$peer" ] || (cd ../shared/peers/wgpu-blinn && CARGO_TARGET_DIR="$PEER_TARGET" cargo build --release -q)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for seg in 64 512; do
    sed "s/^tessellation = .*/tessellation = $seg/" ../shared/peers/compare/peer-sphere.toml > "$work/scene-$seg.toml"
done
# pair: the peer's shader, shadelab's variant and build.
pairs=("blinn-pixel phong/blinn-phong spec" "blinn-vertex gouraud/blinn-phong spec" "flat-color phong/blinn-phong floor")
for _ in $(seq "$rounds"); do
    for seg in 64 512; do
        for pair in "${pairs[@]}"; do
            read -r shader variant build <<< "$pair"
            "$peer" --shader "$shader" --segments "$seg" --size 1280x720 --frames "$frames" --warmup 10 2>/dev/null |
                python3 -c 'import json, sys; print("wgpu", sys.argv[1], sys.argv[2], json.load(sys.stdin)["gpu_ms_median"])' \
                    "$shader" "$seg"
            "$bin" bench --scene "$work/scene-$seg.toml" --variants "$variant" --builds "$build" --tess scene \
                --size 1280x720 --frames "$frames" --warmup 10 --out "$work/b" --validation off --only draw \
                --encode driver,exact >/dev/null 2>&1
            python3 - "$work/b/bench.json" "$shader" "$seg" <<'PY'
import json, sys
for row in json.load(open(sys.argv[1]))["rows"]:
    print(row["encode"], sys.argv[2], sys.argv[3], row["gpu_median_ms"])
PY
        done
    done
done > "$work/times.txt"
python3 - "$work/times.txt" "$rounds" "$frames" "$revision" "$(nproc)" > docs/peer/ratios.md <<'PY'
import collections, statistics, sys
path, rounds, frames, revision, cores = sys.argv[1:]
times = collections.defaultdict(list)
for line in open(path):
    who, pair, seg, ms = line.split()
    times[(who, pair, int(seg))].append(float(ms))
m = {k: statistics.median(v) for k, v in times.items()}
print(f"`docs/peer/make.sh`: the peer's sphere at 1280 × 720, {rounds} rounds of {frames} frames alternating between")
print(f"the programs, on {cores} cores, shadelab at revision {revision}; medians in ms. Like for like, both through an")
print("sRGB attachment's encode (shadelab's `--encode driver`); shadelab's exact encode, timed frame by frame beside")
print("it, is a column of its own.")
print()
print("| pair | segments | wgpu ms | shadelab driver ms | driver / wgpu | shadelab exact ms | exact / driver |")
print("|---|---|---|---|---|---|---|")
for pair in ["blinn-pixel", "blinn-vertex", "flat-color"]:
    for seg in [64, 512]:
        w, d, e = m[("wgpu", pair, seg)], m[("driver", pair, seg)], m[("exact", pair, seg)]
        print(f"| {pair} | {seg} | {w:.2f} | {d:.2f} | {d / w:.2f} | {e:.2f} | {e / d:.2f} |")
PY
cat docs/peer/ratios.md
scripts/bench-sources.sh > docs/peer/sources.txt

# The same image: each program's render of the sphere, compared (docs/peer/README.md includes the table).
scene="$(realpath ../shared/peers/compare/peer-sphere.toml)"
row() { # label, peer shader, shadelab interpolation, map, encode
    "$peer" --shader "$2" --segments 64 --size 1280x720 --out "docs/peer/wgpu-$2.png" >/dev/null
    "$bin" render --scene "$scene" --interp "$3" --reflect blinn-phong --size 1280x720 --encode "$5" \
        --out "docs/peer/shadelab-$3-blinn-phong.png" >/dev/null
    "$bin" compare "docs/peer/wgpu-$2.png" "docs/peer/shadelab-$3-blinn-phong.png" --map "docs/peer/$4" --json |
        python3 -c '
import json, sys
a = json.load(sys.stdin)["all"]
psnr = "inf" if a["psnr"] is None else "%.1f" % a["psnr"]
print("| %s | %s | %.6f | %s | %.4f | %.6f |" % (sys.argv[1], sys.argv[2], a["rmse"], psnr, a["max_abs"], a["flip"]))' "$1" "$5"
}
{
    echo "\`docs/peer/make.sh\`, shadelab at revision $revision: each pair rendered by both programs and compared"
    echo "(\`shadelab compare\`, measured as the 8-bit PNGs both write); shadelab's PNG by either encode."
    echo
    echo "| pair | shadelab's encode | RMSE | PSNR dB | largest difference | FLIP |"
    echo "|---|---|---|---|---|---|"
    row "per pixel: \`blinn-pixel\` and \`phong/blinn-phong\`" blinn-pixel phong flip-map.png exact
    row "per vertex: \`blinn-vertex\` and \`gouraud/blinn-phong\`" blinn-vertex gouraud flip-map-vertex.png exact
    row "per pixel: \`blinn-pixel\` and \`phong/blinn-phong\`" blinn-pixel phong flip-map.png driver
    row "per vertex: \`blinn-vertex\` and \`gouraud/blinn-phong\`" blinn-vertex gouraud flip-map-vertex.png driver
} > docs/peer/same-image.md
cat docs/peer/same-image.md
