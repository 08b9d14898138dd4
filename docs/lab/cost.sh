#!/usr/bin/env bash
# What the lab costs: the demo with the panel open on the bunny and on the default scene at 1024x768, 300 frames
# each, its exit summary's GPU times of the views and of the UI overlay and how often the UI was drawn anew (whole,
# or only where it changed; the rest of the frames lay the image of the last over the views); and a `settle` (the exact reference and FLIP of
# the still view, the label's number) on each, three times. Run from the repository root after `cargo build
# --release` (SHADELAB names another binary); needs an X display or xvfb-run. Writes docs/lab/cost.md, which
# docs/lab.md includes. Takes about a minute.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
out="$(realpath docs/lab)"
scenes=("$(realpath assets/scenes/bunny.toml)" default)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
x=(xvfb-run -a -s "-screen 0 1280x1024x24")
if [ -n "${DISPLAY:-}" ]; then x=(); fi
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p')
{
    echo "The lab with its panel open, 1024x768, 300 frames on $device, by \`docs/lab/cost.sh\`:"
    echo
    echo "| scene | views (GPU ms a frame) | UI overlay (GPU ms a frame) | UI / views | UI drawn anew |"
    echo "|---|---|---|---|---|"
    for scene in "${scenes[@]}"; do
        summary=$("${x[@]}" "$bin" demo --scene "$scene" --panel --size 1024x768 --frames 300 2>/dev/null)
        views=$(sed -n 's/^views: \([0-9.]*\) ms.*/\1/p' <<< "$summary")
        ui=$(sed -n 's/^UI overlay: \([0-9.]*\) ms.*/\1/p' <<< "$summary")
        anew=$(sed -n 's/^UI drawn anew on \([0-9]*\) of the \([0-9]*\) frames.*(\([0-9]*\) of them.*/\1 of \2 frames (\3 only where it changed)/p' <<< "$summary")
        ratio=$(awk -v u="$ui" -v v="$views" 'BEGIN { printf "%.3f", u / v }')
        echo "| $(basename "$scene" .toml) | $views | $ui | $ratio | $anew |"
    done
    echo
    echo "A \`settle\` with the labels on (the view still: its exact reference and FLIP, on all $(nproc) cores):"
    echo
    echo "| scene | seconds a measurement (mean of 3 settles) |"
    echo "|---|---|"
    printf 'frames 2\nsettle\nset camera.fov 41\nframes 2\nsettle\nset camera.fov 40\nframes 2\nsettle\nquit\n' > settle.txt
    for scene in "${scenes[@]}"; do
        summary=$("${x[@]}" "$bin" demo --scene "$scene" --size 1024x768 --script settle.txt 2>/dev/null)
        seconds=$(sed -n 's/^\([0-9]*\) error measurements against the exact reference, \([0-9.]*\) s each.*/\2/p' <<< "$summary")
        echo "| $(basename "$scene" .toml) | $seconds |"
    done
} > "$out/cost.md"
cat "$out/cost.md"
