#!/usr/bin/env bash
# Where the time against the wgpu peer goes at 64 segments: shadelab's last step finds each colour's exactly
# rounded 8-bit code (shaders/include/srgb_encode.glsl: an estimate, and a look-up in the table of thresholds
# where the estimate lies near a boundary), which the peer leaves to its driver's encoder. This builds two
# variants of this revision in a temporary worktree, each with one piece of that step taken out, and times them
# beside this revision's binary and the peer on the peer's sphere (64 segments, 1280 x 720, rounds alternating):
#   constant  the floor writes one constant colour, as the peer's flat-color shader does (its code is folded
#             away when the shader is compiled), instead of a per-pixel ramp exactly encoded;
#   estimate  every colour's code is the estimate rounded, without the table's look-up (not exact: a code off in
#             about one channel value in 17 near a boundary); the rest as this revision.
# Run from the repository root after `cargo build --release` (SHADELAB names another binary; CARGO_TARGET_DIR
# is honoured); needs the peer (../shared/peers/compare/run.sh builds it). Writes docs/peer/encode.md, which the
# README includes. ROUNDS (default 5) and FRAMES (60) as arguments. Takes about five minutes on 2 cores.
set -euo pipefail
rounds="${1:-5}"
frames="${2:-60}"
root="$(pwd)"
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
peer="${PEER_TARGET:-$HOME/.cache/shadelab-peer-target}/release/wgpu-blinn"
[ -x "$peer" ] || { echo "no peer at $peer: run ../shared/peers/compare/run.sh once" >&2; exit 1; }
revision="$(git rev-parse --short=12 HEAD)"
work="$(mktemp -d)"
tree="$work/tree"
cleanup() {
    git -C "$root" worktree remove --force "$tree" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
git worktree add --detach "$tree" HEAD >/dev/null 2>&1
target="${CARGO_TARGET_DIR:-$root/target}"

# Builds the worktree with one edit (FILE, the exact text to replace, its replacement) into $work/NAME.
variant() {
    local name="$1" file="$2" from="$3" to="$4"
    git -C "$tree" checkout -- .
    python3 - "$tree/$file" "$from" "$to" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"{path}: the text to replace is not there once: {old!r}")
open(path, "w").write(text.replace(old, new))
PY
    (cd "$tree" && CARGO_TARGET_DIR="$target" cargo build --release --quiet)
    cp "$target/release/shadelab" "$work/$name"
}
variant constant shaders/floor.frag "o_color = stored(vec4(colour, 1.0), STORE);" \
    "o_color = stored(vec4(0.8, 0.2, 0.2, 1.0), STORE);"
variant estimate shaders/include/srgb_encode.glsl "if (abs(fract(estimate) - 0.5) < SRGB_MARGIN) {" "if (false) {"
# The target folder's binary is this revision's again (the variants' builds replaced it).
git -C "$tree" checkout -- .
if [ "$(realpath "$target/release/shadelab")" = "$bin" ]; then
    (cd "$root" && touch build.rs && cargo build --release --quiet)
fi

sed "s/^tessellation = .*/tessellation = 64/" ../shared/peers/compare/peer-sphere.toml > "$work/scene.toml"
shadelab() { # binary, build, variant
    "$1" bench --scene "$work/scene.toml" --variants "$3" --builds "$2" --tess scene --size 1280x720 \
        --frames "$frames" --warmup 10 --out "$work/b" --validation off --only draw >/dev/null 2>&1
    python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["rows"][0]["gpu_median_ms"])' "$work/b/bench.json"
}
wgpu() { # shader
    "$peer" --shader "$1" --segments 64 --size 1280x720 --frames "$frames" --warmup 10 2>/dev/null |
        python3 -c 'import json, sys; print(json.load(sys.stdin)["gpu_ms_median"])'
}
for _ in $(seq "$rounds"); do
    for shader in flat-color blinn-pixel blinn-vertex; do
        echo "wgpu $shader $(wgpu "$shader")"
    done
    echo "shadelab flat-color $(shadelab "$bin" floor phong/blinn-phong)"
    echo "constant flat-color $(shadelab "$work/constant" floor phong/blinn-phong)"
    echo "estimate flat-color $(shadelab "$work/estimate" floor phong/blinn-phong)"
    echo "shadelab blinn-pixel $(shadelab "$bin" spec phong/blinn-phong)"
    echo "estimate blinn-pixel $(shadelab "$work/estimate" spec phong/blinn-phong)"
    echo "shadelab blinn-vertex $(shadelab "$bin" spec gouraud/blinn-phong)"
    echo "estimate blinn-vertex $(shadelab "$work/estimate" spec gouraud/blinn-phong)"
done > "$work/times.txt"

python3 - "$work/times.txt" "$rounds" "$frames" "$revision" "$(nproc)" > docs/peer/encode.md <<'PY'
import collections, statistics, sys
path, rounds, frames, revision, cores = sys.argv[1:]
times = collections.defaultdict(list)
for line in open(path):
    who, pair, ms = line.split()
    times[(who, pair)].append(float(ms))
median = {k: statistics.median(v) for k, v in times.items()}
print(f"`docs/peer/encode.sh`: the peer's sphere at 64 segments, 1280 × 720, {rounds} alternating rounds of {frames}")
print(f"frames on {cores} cores, shadelab at revision {revision}; medians in ms and their ratio to the peer's.")
print()
print("| pair | shadelab as it is | ratio | floor of one constant colour | ratio | codes not exact (no look-up) | ratio | wgpu |")
print("|---|---|---|---|---|---|---|---|")
for pair in ["flat-color", "blinn-pixel", "blinn-vertex"]:
    w = median[("wgpu", pair)]
    cells = []
    for who in ["shadelab", "constant", "estimate"]:
        if (who, pair) in median:
            cells += [f"{median[(who, pair)]:.2f}", f"{median[(who, pair)] / w:.2f}"]
        else:
            cells += ["—", "—"]
    print(f"| {pair} | " + " | ".join(cells) + f" | {w:.2f} |")
PY
cat docs/peer/encode.md
