#!/usr/bin/env bash
# What writing each timestamp twice buys on lavapipe: the demo's per-view GPU times of a two-view frame (a costly
# view, then a cheap one) with the lavapipe measure and without it (SHADELAB_DEVICE_MASK=driver: as on a driver
# shadelab has no measures for). Run from the repository root after `cargo build --release` (SHADELAB names
# another binary), on the machine whose driver is measured; needs an X display or xvfb-run. Writes
# docs/devices/timestamps.md, which docs/models.md includes. Takes about half a minute.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
out="$(realpath docs/devices)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
x=(xvfb-run -a -s "-screen 0 1280x1024x24")
if [ -n "${DISPLAY:-}" ]; then x=(); fi
views() { # mask; prints the demo's "each view" times
    SHADELAB_DEVICE_MASK="$1" "${x[@]}" "$bin" demo --compare phong/cook-torrance,flat/lambert --frames 60 \
        --size 800x400 --labels off 2>/dev/null | sed -n 's/.*(each view: \(.*\) ms).*/\1/p'
}
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*, \(.*\) (default)$/\1, \2/p')
twice=$(views "")
once=$(views driver)
{
    echo "On $device, by \`docs/devices/make.sh\` (\`demo --compare phong/cook-torrance,flat/lambert\`, 800x400,"
    echo "mean GPU ms of each view over the timed frames of 60):"
    echo
    echo "| timestamps | phong/cook-torrance | flat/lambert |"
    echo "|---|---|---|"
    echo "| each written twice (lavapipe's measure) | ${twice/, / | } |"
    echo "| each written once (\`SHADELAB_DEVICE_MASK=driver\`) | ${once/, / | } |"
} > "$out/timestamps.md"
cat "$out/timestamps.md"
