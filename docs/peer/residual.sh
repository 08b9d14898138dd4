#!/usr/bin/env bash
# Where shadelab's time against the wgpu peer goes at 64 segments, like for like (both through an sRGB
# attachment's encode: shadelab's `--encode driver`), and what its exact encode costs. Builds variants of this
# revision in a temporary worktree, each with one piece of the shaders taken out, and times them beside this
# revision's binary and the peer on the peer's sphere (64 segments, 1280 x 720, rounds alternating):
#   guards    the NaN/Inf guards of docs/models.md out: zero-length normal and view vector, a point light on the
#             surface, an undefined half vector, safe_pow's 0^0 (plain normalize and pow, as the peer has);
#   terms     the term mask a constant (all terms) instead of a push constant the shader branches on;
#   lobe      Blinn-Phong's lobe as the peer's, (n.h)^m_shi, without its scale and energy normalisation;
#   loop      the light loop as the peer's one light: read once, a point light, no kind, cone or reach;
#   split     the lit colour in one part: the specular added into the part a texture would modulate;
#   equation  guards, terms, lobe and loop, and no emission term: the peer's equation (i = m_amb S_amb + diffuse +
#             specular);
#   select    the exact encode's look-up without a branch: the threshold read for every channel and selected
#             where the estimate lies near a boundary;
#   estimate  the exact encode without its look-up: every code the estimate rounded (not exact: a code off in
#             about one channel value in 17 near a boundary).
# The last two are timed with both encodes in one run, as this revision is, for the exact encode's cost.
# Run from the repository root (CARGO_TARGET_DIR is honoured; this revision as committed is built beside the
# variants, and the binary there built again from the tree at the end); needs the peer (docs/peer/make.sh builds it). Writes docs/peer/residual.md, which the
# docs/benchmarks.md includes. ROUNDS (default 9) and FRAMES (60) as arguments. Takes about sixteen minutes on 2 cores.
set -euo pipefail
rounds="${1:-9}"
frames="${2:-60}"
root="$(pwd)"
peer="${PEER_TARGET:-$HOME/.cache/shadelab-peer-target}/release/wgpu-blinn"
[ -x "$peer" ] || { echo "no peer at $peer: run docs/peer/make.sh once" >&2; exit 1; }
revision="$(git rev-parse --short=12 HEAD)"
. scripts/worktree.sh
worktree_at HEAD

# Builds the worktree with edits (triples: FILE, the exact text to replace, its replacement) into $work/NAME.
variant() {
    local name="$1"
    shift
    git -C "$tree" checkout -- .
    while [ "$#" -gt 0 ]; do
        python3 - "$tree/$1" "$2" "$3" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"{path}: the text to replace is not there once: {old!r}")
open(path, "w").write(text.replace(old, new))
PY
        shift 3
    done
    build_worktree "$name"
}
ill=shaders/include/illumination.glsl
guards=(
    "$ill" "    vec3 n = n2 > MIN_LENGTH2 ? normal * inversesqrt(n2) : vec3(0.0, 0.0, 1.0);
    vec3 v = v2 > MIN_LENGTH2 ? to_eye * inversesqrt(v2) : n;
    if (n2 <= MIN_LENGTH2) {
        n = v; // zero-length normal: shade as if the surface faced the viewer
    }" "    vec3 n = normal * inversesqrt(n2);
    vec3 v = to_eye * inversesqrt(v2);"
    "$ill" "        if (!directional && l2 <= MIN_LENGTH2) {
            continue;
        }" ""
    "$ill" "    if (h2 <= MIN_LENGTH2) {
        return vec3(0.0); // l = -v: the half vector is undefined (viewer looks into the light from behind)
    }" ""
    "$ill" "    if (x <= 0.0) {
        return e <= 0.0 ? 1.0 : 0.0;
    }
    return pow(x, e);" "    return pow(x, e);"
)
terms=(shaders/include/scene.glsl "    return pc.terms & ~mapped;"
    "    return (TERM_AMBIENT | TERM_DIFFUSE | TERM_SPECULAR | TERM_EMISSION) & ~mapped;")
lobe=("$ill" "        return matched * (safe_pow(max(nh, 0.0), shininess) * s.lobe_scale.y * mix(1.0, nl, material.specular.w));"
    "        return vec3(safe_pow(max(nh, 0.0), shininess));")
# The one light the scene has as the peer has it: LIGHT_COUNT is 1, so the loop unrolls to one pass when the
# pipeline is built either way; what goes is what the peer lacks, the kind's select, the cone and its reach.
loop=("$ill" "        bool directional = (LIGHT_KINDS & (1u << k)) != 0u;
        vec3 lv = directional ? light_position.xyz : light_position.xyz - position;" "        vec3 lv = light_position.xyz - position;"
    "$ill" "        float reach = 1.0;
        if ((LIGHT_KINDS & (1u << (k + 16u))) != 0u) {
            float s = clamp((dot(products.spot.xyz, -l) - products.spot.w) * products.diffuse.w, 0.0, 1.0);
            reach = s * s;
            if (reach <= 0.0) {
                continue; // outside the cone
            }
        }" "        const float reach = 1.0;"
    "$ill" "    uint count = min(LIGHT_COUNT, MAX_LIGHTS);
    for (uint k = 0u; k < count; ++k) {" "    for (uint k = 0u; k < 1u; ++k) {")
# Alone, the point light's guard goes with the kind it tests (the guards take it out otherwise).
alone=("$ill" "        if (!directional && l2 <= MIN_LENGTH2) {
            continue;
        }" "")
split=("$ill" "            lit.specular += products.specular.rgb * specular_factor(n, v, l, nl, t, surface) * reach;"
    "            lit.base += products.specular.rgb * specular_factor(n, v, l, nl, t, surface) * reach;")
emission=("$ill" "        lit.specular += current.object.emission.rgb; // m_emi: emitted, so no texture modulates it" "")
select=(shaders/include/srgb_encode.glsl "    uint code = uint(estimate + 0.5);
    if (abs(fract(estimate) - 0.5) < SRGB_MARGIN) {
        uint m = min(uint(estimate), 254u);
        code = c >= srgb_threshold(m) ? m + 1u : m;
    }" "    uint m = min(uint(estimate), 254u);
    uint decided = c >= srgb_threshold(m) ? m + 1u : m;
    uint code = abs(fract(estimate) - 0.5) < SRGB_MARGIN ? decided : uint(estimate + 0.5);")
variant shadelab
variant guards "${guards[@]}"
variant terms "${terms[@]}"
variant lobe "${lobe[@]}"
variant loop "${loop[@]}" "${alone[@]}"
variant split "${split[@]}"
variant equation "${guards[@]}" "${terms[@]}" "${lobe[@]}" "${loop[@]}" "${emission[@]}"
variant select "${select[@]}"
variant estimate shaders/include/srgb_encode.glsl "if (abs(fract(estimate) - 0.5) < SRGB_MARGIN) {" "if (false) {"
# The target folder's binary is this revision's again (the variants' builds replaced it).
git -C "$tree" checkout -- .
rebuild_here

sed "s/^tessellation = .*/tessellation = 64/" ../shared/peers/compare/peer-sphere.toml > "$work/scene.toml"
shadelab() { # name, encodes: one line per row, "name:encode pair ms"
    "$work/$1" bench --scene "$work/scene.toml" --variants phong/blinn-phong,gouraud/blinn-phong --builds spec,floor \
        --tess scene --size 1280x720 --frames "$frames" --warmup 10 --out "$work/b" --validation off --only draw \
        --encode "$2" > "$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
    python3 - "$work/b/bench.json" "$1" <<'PY'
import json, sys
pairs = {("-", "floor"): "flat-color", ("phong/blinn-phong", "spec"): "blinn-pixel", ("gouraud/blinn-phong", "spec"): "blinn-vertex"}
for r in json.load(open(sys.argv[1]))["rows"]:
    print(f"{sys.argv[2]}:{r['encode']} {pairs[(r['variant'], r['build'])]} {r['gpu_median_ms']}")
PY
}
# Each round runs the programs in a new order (a program's place in the round changed its times
# here), and each line carries its round, so that a shaded pair is also compared with its own floor timed in the
# same process, frame by frame (which no drift between processes reaches).
for r in $(seq "$rounds"); do
    for who in $(printf '%s\n' wgpu shadelab guards terms lobe loop split equation select estimate |
        shuf --random-source=<(yes "$r")); do
        case "$who" in
            wgpu)
                for shader in flat-color blinn-pixel blinn-vertex; do
                    "$peer" --shader "$shader" --segments 64 --size 1280x720 --frames "$frames" --warmup 10 \
                        2>/dev/null | python3 -c 'import json, sys; print("wgpu", sys.argv[1], json.load(sys.stdin)["gpu_ms_median"])' "$shader"
                done ;;
            shadelab) shadelab shadelab driver,exact ;;
            select | estimate) shadelab "$who" driver,exact ;;
            *) shadelab "$who" driver ;;
        esac | sed "s/^/$r /"
    done
done > "$work/times.txt"

python3 - "$work/times.txt" "$rounds" "$frames" "$revision" "$(nproc)" > docs/peer/residual.md <<'PY'
import collections, statistics, sys
path, rounds, frames, revision, cores = sys.argv[1:]
times = collections.defaultdict(dict)
for line in open(path):
    r, who, pair, ms = line.split()
    times[who][(int(r), pair)] = float(ms)
def median(who, pair):
    return statistics.median(v for (r, p), v in times[who].items() if p == pair)
def over_floor(who, pair, floor):
    return statistics.median(v / times[who][(r, floor)] for (r, p), v in times[who].items() if p == pair)
columns = [("shadelab:driver", "driver"), ("guards:driver", "no guards"), ("terms:driver", "terms constant"),
           ("lobe:driver", "the peer's lobe"),
           ("loop:driver", "one light, as the peer's"), ("split:driver", "one part"), ("equation:driver", "the peer's equation"), ("shadelab:exact", "exact")]
head = "| pair | " + " | ".join(name for _, name in columns) + " | wgpu |"
rule = "|---|" + "---|" * (len(columns) + 1)
print(f"`docs/peer/residual.sh`: the peer's sphere at 64 segments, 1280 × 720, {rounds} rounds of {frames} frames, the")
print(f"programs in a new order each round, on {cores} cores, shadelab at revision {revision}. Every column but the")
print("exact one draws through the driver's encode, as the peer does.")
print()
print("Each column's median time over the peer's (wgpu: its median in ms):")
print()
print(head)
print(rule)
for pair in ["flat-color", "blinn-vertex", "blinn-pixel"]:
    w = median("wgpu", pair)
    cells = [f"{median(who, pair) / w:.2f}" for who, _ in columns]
    print(f"| {pair} | " + " | ".join(cells) + f" | {w:.2f} ms |")
print()
print("Each shaded pair over its own floor, timed in the same run (shadelab: the floor, frame by frame; wgpu: its")
print("flat-color, the run before), medians over the rounds; the last row is shadelab's over the peer's:")
print()
print(head)
print(rule)
for pair in ["blinn-vertex", "blinn-pixel"]:
    w = over_floor("wgpu", pair, "flat-color")
    cells = [f"{over_floor(who, pair, 'flat-color'):.2f}" for who, _ in columns]
    print(f"| {pair} | " + " | ".join(cells) + f" | {w:.2f} |")
w = over_floor("wgpu", "blinn-pixel", "flat-color")
cells = [f"{over_floor(who, 'blinn-pixel', 'flat-color') / w:.2f}" for who, _ in columns]
print("| blinn-pixel, over the peer's | " + " | ".join(cells) + " | 1.00 |")
print()
print("The exact encode over the driver's, each timed frame by frame in one run; beside this revision's, the look-up")
print("made without a branch, and the estimate alone (not exact):")
print()
print("| pair | exact | look-up selected | no look-up (not exact) |")
print("|---|---|---|---|")
def exact_over_driver(who, pair):
    e, d = times[who + ":exact"], times[who + ":driver"]
    return statistics.median(e[k] / d[k] for k in e if k[1] == pair and k in d)
for pair in ["flat-color", "blinn-vertex", "blinn-pixel"]:
    cells = [f"{exact_over_driver(who, pair):.2f}" for who in ["shadelab", "select", "estimate"]]
    print(f"| {pair} | " + " | ".join(cells) + " |")
PY
cat docs/peer/residual.md
