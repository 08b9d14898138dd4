#!/usr/bin/env bash
# Live planning, measured and seen: the default scene's error models fitted (the standard ladder) and checked on
# held-back views (`shadelab error-model --check`, writing docs/live/models.json and models.md); then, for the
# default scene, the bunny, five objects at five distances and fuze.ply (made elsewhere; where ../shared/content
# holds it), the demo with `--auto 0.02` zoomed out in steps and back in, each step settled, its frame saved as
# drawn (the plan) and its scene as declared, whose exact reference is rendered beside it (docs/live/zoom/*.png);
# each object's choice, size, predicted and measured FLIP mean and 99th percentile over its own pixels and its
# verdict against the bound, and the GPU time against the all-finest baseline timed in the same frames
# (docs/live/zoom.md); the faults the tail catches (docs/live/tail.sh); and the
# docs/lab.md's screenshot (docs/live/planning.png, by docs/live/planning.txt). Run from the repository root after
# `cargo build --release` (SHADELAB names another binary); needs an X display or xvfb-run. About half an hour on
# 2 cores (the bunny's and the five objects' models are fitted by the demo as a user's would be).
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
root="$(pwd)"
out="$(realpath docs/live)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
x=(xvfb-run -a -s "-screen 0 1280x1024x24")
if [ -n "${DISPLAY:-}" ]; then x=(); fi
size=640x480
models="$work/models"
"$bin" error-model --check --cache "$models" --out "$out/models.json" > /dev/null
# What a viewer twice as far away (134 pixels per degree) buys: the same fit seen there.
"$bin" error-model --ppd 134 --cache "$models" --out "$out/models-far.json" > /dev/null
rm -rf "$out/zoom"
mkdir -p "$out/zoom"
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p')

# series NAME SCENE ZOOM... : one zoom series; each ZOOM is a wheel step count taken before a step (0: none).
series() {
    local name=$1 scene=$2 path=$2
    shift 2
    [ -f "$root/$scene" ] && path="$root/$scene"
    local script="$work/$name.txt" k=0
    : > "$script"
    for z in "$@"; do
        k=$((k + 1))
        [ "$z" = 0 ] || echo "zoom $z" >> "$script"
        printf 'frames 200\nsettle\nsave %s\nscreenshot %s\nframes 2\n' "$work/$name-$k.toml" "$out/zoom/$name-$k.png" \
            >> "$script"
    done
    echo "quit" >> "$script"
    (cd "$work" && "${x[@]}" "$bin" demo --scene "$path" --auto 0.02 --model-cache "$models" --size $size \
        --labels off --script "$script" 2> /dev/null) > "$work/$name.out"
    for k in $(seq 1 $#); do
        "$bin" reference --scene "$work/$name-$k.toml" --size $size --out "$out/zoom/$name-$k-truth.png" > /dev/null
    done
    python3 - "$work/$name.out" "$name" "$scene" <<'EOF'
import re, sys
text, name, scene = open(sys.argv[1]).read(), sys.argv[2], sys.argv[3]
steps = []
for line in text.splitlines():
    if line.startswith("plan: view 0 FLIP "):
        steps.append([])
    m = re.match(r"plan: (.+?) (\S+/\S+)( \d+)? at (.+?): predicted (\S+) / (\S+), measured (\S+) / (\S+) over its (\d+) px "
                 r"\(mean / p99\): (within|OVER)", line)
    if m and steps:
        steps[-1].append(m.groups())
print(f"**{name}** (`--scene {scene}`):\n")
# Paths from the repository's root: docs/lab.md includes this file as it is.
print("| step | planned (as drawn) | exact reference |\n|---|---|---|")
for k in range(1, len(steps) + 1):
    print(f"| {k} | ![planned, step {k}](/docs/live/zoom/{name}-{k}.png) | ![truth, step {k}](/docs/live/zoom/{name}-{k}-truth.png) |")
print("\n| step | object | choice | size | pixels | predicted mean / p99 | measured mean / p99 | bound |")
print("|---|---|---|---|---|---|---|---|")
for k, step in enumerate(steps, 1):
    for (obj, variant, tess, size, pm, pt, mm, mt, px, verdict) in step:
        print(f"| {k} | {obj} | {variant}{tess or ''} | {size} | {px} | {pm} / {pt} | {mm} / {mt} | {verdict} |")
for line in text.splitlines():
    if line.startswith("live planning: "):
        print("\n" + line[len("live planning: "):] + ".")
print()
EOF
}

{
    echo "\`demo --auto 0.02\` at $size on $device, by \`docs/live/make.sh\` (revision $(git rev-parse --short HEAD)):"
    echo "each scene zoomed out in steps and back in, each step settled; per step the frame as planned beside the exact"
    echo "reference of the scene as declared, and each object's choice at its projected size (the diameter of its"
    echo "bounding sphere on screen), the FLIP mean and 99th percentile over its own pixels its model predicted and the"
    echo "lab measured, and its verdict against the bound (mean <= 0.02, p99 <= 0.2; an object of a few pixels may be"
    echo "over it, its 99th percentile being its worst pixel)."
    echo
    series default default 0 -8 -8 22
    series bunny assets/scenes/bunny.toml 0 -10 -10 20
    series distances assets/scenes/distances.toml 0 -6 12
    if [ -f "$root/../shared/content/fuze/fuze.ply" ]; then
        echo "A model made elsewhere: fuze.ply (binary PLY with vertex colours and a texture) from the trimesh"
        echo "repository (\`models/fuze.ply\`, MIT licence), as it is. Its label is a detailed texture seen minified:"
        echo "the rasteriser samples its mipmaps, the exact reference the full texture at each pixel's centre (one"
        echo "sample a pixel, as the window draws), so even the finest candidate measures over the bound, more so as"
        echo "the bottle shrinks: the reference's aliasing, which the model predicts, not a candidate's fault."
        echo
        series fuze ../shared/content/fuze/fuze.ply 0 -8 -8 16
    fi
} > "$out/zoom.md"
cd "$root"
./docs/live/tail.sh > /dev/null
"${x[@]}" "$bin" demo --auto 0.02 --model-cache "$models" --size 1100x640 --script docs/live/planning.txt > /dev/null 2>&1
cat "$out/models.md" "$out/zoom.md"
