#!/usr/bin/env bash
# One command for anyone with a GPU (or none: lavapipe): on the device shadelab picks (or SHADELAB_DEVICE names,
# an index or part of a name from `shadelab devices`), runs the GPU tests, the exact-reference comparison,
# `bench --quick`, `chart --quick` and, where the wgpu peer is at hand, the side-by-side timing, and writes
# everything into one report folder, so that results from different machines compare file by file.
#
# Usage: scripts/gpu-check.sh [OUT_DIR]   (default: gpu-check-<date>; never an existing folder)
# Environment: SHADELAB_DEVICE (default auto), SHADELAB_DEVICE_MASK (passed on: run as a device lacking what it
# names), PEER_COMPARE (the peer's compare/run.sh; default ../shared/peers/compare/run.sh when it exists).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-gpu-check-$(date +%Y%m%d-%H%M%S)}"
if [ -e "$out" ]; then
    echo "gpu-check: $out exists; name a new folder (the report never overwrites one)" >&2
    exit 2
fi
mkdir -p "$out"
out="$(realpath "$out")"
device="${SHADELAB_DEVICE:-auto}"
target="${CARGO_TARGET_DIR:-target}"
status=0
step() { # name, command...: runs the command with its output in OUT/name.txt; notes failure and goes on
    local name="$1"
    shift
    echo "gpu-check: $name"
    if "$@" > "$out/$name.txt" 2>&1; then
        echo "- $name: ok" >> "$out/summary.md"
    else
        echo "- $name: FAILED (see $name.txt)" >> "$out/summary.md"
        status=1
    fi
}
{
    echo "# shadelab gpu-check"
    echo
    echo "Revision $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(date -u +%Y-%m-%dT%H:%MZ), device \`$device\`,"
    echo "mask \`${SHADELAB_DEVICE_MASK:-none}\`, CPU $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | xargs || echo unknown)."
    echo
} > "$out/summary.md"
cargo build --release --locked
bin="$(realpath "$target/release/shadelab")"
step devices "$bin" devices
# The GPU tests take the device `auto` picks (SHADELAB_DEVICE_MASK applies to them as well).
# (One test binary, `suite`: its modules picked by name.)
step tests cargo test --release --locked --test suite -- variants:: oracle:: flat_paths:: builds:: \
    reference:: interp_space:: cutout:: device_mask::
accuracy() { # the default scene rendered, its exact reference, and the difference of the two
    "$bin" render --device "$device" --out "$out/render.exr" &&
        "$bin" reference --out "$out/reference.exr" &&
        "$bin" compare "$out/render.exr" "$out/reference.exr" --scene default --json
}
step accuracy accuracy
step bench "$bin" bench --quick --device "$device" --out "$out/bench"
step chart "$bin" chart --quick --device "$device" --out "$out/chart"
peer="${PEER_COMPARE:-../shared/peers/compare/run.sh}"
if [ -x "$peer" ] || [ -f "$peer" ]; then
    step peer bash "$peer" "$bin" 3 60
else
    echo "- peer: skipped (set PEER_COMPARE to the wgpu peer's compare/run.sh)" >> "$out/summary.md"
fi
echo "gpu-check: report in $out (summary.md)"
exit "$status"
