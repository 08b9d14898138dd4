#!/usr/bin/env bash
# What the lab's UI costs beside the views: the demo with the panel open on the bunny and on the default scene
# at 1024x768, 300 frames each, its exit summary's GPU times of the views and of the UI overlay, and how often
# the UI was drawn anew (the rest of the frames lay the image of the last over the views). Run from the
# repository root after `cargo build --release` (SHADELAB names another binary); needs an X display or
# xvfb-run. Writes docs/lab/ui-cost.md, which the README includes. Takes about half a minute.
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
    echo "The lab with its panel open, 1024x768, 300 frames on $device, by \`docs/lab/ui-cost.sh\`:"
    echo
    echo "| scene | views (GPU ms a frame) | UI overlay (GPU ms a frame) | UI / views | UI drawn anew |"
    echo "|---|---|---|---|---|"
    for scene in "${scenes[@]}"; do
        summary=$("${x[@]}" "$bin" demo --scene "$scene" --panel --size 1024x768 --frames 300 2>/dev/null)
        views=$(sed -n 's/^views: \([0-9.]*\) ms.*/\1/p' <<< "$summary")
        ui=$(sed -n 's/^UI overlay: \([0-9.]*\) ms.*/\1/p' <<< "$summary")
        anew=$(sed -n 's/^UI drawn anew on \([0-9]*\) of the \([0-9]*\) frames.*/\1 of \2 frames/p' <<< "$summary")
        ratio=$(awk -v u="$ui" -v v="$views" 'BEGIN { printf "%.3f", u / v }')
        echo "| $(basename "$scene" .toml) | $views | $ui | $ratio | $anew |"
    done
} > "$out/ui-cost.md"
cat "$out/ui-cost.md"
