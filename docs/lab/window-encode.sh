#!/usr/bin/env bash
# What the window's encode costs: the demo on the default scene and on the wgpu peer's sphere (64 segments),
# 1280 x 720, one view, no labels, exact and driver encodes in alternating rounds; each run's mean GPU time of
# the views a frame (the demo's own report), the median over the rounds. Writes docs/lab/window-encode.md, which
# docs/lab.md's "The window's encode" includes. Run from the repository root after `cargo build --release`
# (SHADELAB names another binary); needs a display (DISPLAY, or Xvfb, which it starts). ROUNDS (default 5) and
# FRAMES (150) as arguments. Takes about three minutes on 2 cores.
set -euo pipefail
rounds="${1:-5}"
frames="${2:-150}"
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
revision="$(git rev-parse --short=12 HEAD)"
work="$(mktemp -d)"
xvfb=""
cleanup() {
    [ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
if [ -z "${DISPLAY:-}" ]; then
    export DISPLAY=:93
    Xvfb "$DISPLAY" -screen 0 1600x1200x24 >/dev/null 2>&1 &
    xvfb=$!
    sleep 2
fi
sed "s/^tessellation = .*/tessellation = 64/" ../shared/peers/compare/peer-sphere.toml > "$work/peer-sphere.toml"
for _ in $(seq "$rounds"); do
    for scene in default "$work/peer-sphere.toml"; do
        for encode in exact driver; do
            out="$("$bin" demo --scene "$scene" --encode "$encode" --frames "$frames" --size 1280x720 --labels off \
                --validation off 2>&1)"
            # A swapchain that is not sRGB draws exactly whatever was asked: then there is nothing to compare.
            [ "$encode" = exact ] || [[ $out == *"codes: the driver's sRGB encode"* ]] ||
                { echo "the driver did not encode: $out" >&2; exit 1; }
            ms="$(sed -n 's/^views: \([0-9.]*\) ms GPU a frame.*/\1/p' <<< "$out")"
            echo "$(basename "$scene" .toml) $encode $ms"
        done
    done
done > "$work/times.txt"
python3 - "$work/times.txt" "$rounds" "$frames" "$revision" "$(nproc)" > docs/lab/window-encode.md <<'PY'
import collections, statistics, sys
path, rounds, frames, revision, cores = sys.argv[1:]
times = collections.defaultdict(list)
for line in open(path):
    scene, encode, ms = line.split()
    times[(scene, encode)].append(float(ms))
print(f"`docs/lab/window-encode.sh`: the demo at 1280 × 720, one view, {rounds} alternating rounds of {frames} frames")
print(f"on {cores} cores, shadelab at revision {revision}; the views' mean GPU time a frame, medians of the rounds in ms.")
print()
print("| scene | exact | driver | exact / driver |")
print("|---|---|---|---|")
for scene in ["default", "peer-sphere"]:
    e, d = statistics.median(times[(scene, "exact")]), statistics.median(times[(scene, "driver")])
    print(f"| {scene} | {e:.2f} | {d:.2f} | {e / d:.2f} |")
PY
cat docs/lab/window-encode.md
