#!/usr/bin/env bash
# Why "within the tolerance" bounds a tail as well as a mean: the faults a viewer sees first, each made in the
# default scene (and the textured one's checker sphere), measured over the object's own pixels against the exact
# reference of the declared scene — FLIP's mean and its 99th percentile (`compare --scene --object`). Writes
# docs/live/tail.md. Run from the repository root after `cargo build --release` (SHADELAB names another binary);
# about a minute on 2 cores.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
out="$(realpath docs/live)/tail.md"
scenes="$(realpath assets/scenes)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
size=800x600

# One scene file: the default scene with `sed` expression $2 applied (its paths absolute, so it reads from here).
scene() {
    sed -e "$2" "$scenes/$3" | sed -e "s#\"\.\./#\"$scenes/../#" > "$work/$1.toml"
}
scene declared '' default.toml
scene fine 's/^tessellation = 48 .*/tessellation = 256/' default.toml
scene coarse8 's/^tessellation = 48 .*/tessellation = 8/' default.toml
scene coarse24 's/^tessellation = 48 .*/tessellation = 24/' default.toml
scene coarse32 's/^tessellation = 48 .*/tessellation = 32/' default.toml
scene coarse16 's/^tessellation = 48 .*/tessellation = 16/' default.toml
scene sharp 's/^shininess = 48.0 .*/shininess = 400.0/' default.toml
scene sharper 's/^shininess = 48.0 .*/shininess = 800.0/' default.toml
scene unlit '/^translate = \[0.0, 1.0, 0.0\]/a lights = [0]' default.toml
scene textured 's/^tessellation = 48/tessellation = 256/' textured.toml
scene plain '/^texture = "..\/textures\/checker.png"/d; s/^tessellation = 48/tessellation = 256/' textured.toml

row() {
    local what=$1 truth=$2 drawn=$3 interp=$4 drawn_reflect=$5 object=$6
    # The truth is the declared model (blinn-phong); the drawn model may differ (a lost highlight).
    [ -f "$work/$truth-blinn-phong.exr" ] || "$bin" reference --scene "$work/$truth.toml" --reflect blinn-phong \
        --size $size --out "$work/$truth-blinn-phong.exr" > /dev/null
    "$bin" render --scene "$work/$drawn.toml" --interp "$interp" --reflect "$drawn_reflect" --size $size \
        --out "$work/$drawn-$interp-$drawn_reflect.png" > /dev/null
    read -r mean tail pixels < <("$bin" compare "$work/$truth-blinn-phong.exr" "$work/$drawn-$interp-$drawn_reflect.png" \
        --scene "$work/$truth.toml" --object "$object" --json | python3 -c '
import json, sys
o = json.load(sys.stdin)["objects"][0]["all"]
print("%.4f %.3f %d" % (o["flip"], o["flip_tail"], o["pixels"]))')
    local mean_ok tail_ok
    mean_ok=$(python3 -c "print('yes' if $mean <= 0.02 else 'no')")
    tail_ok=$(python3 -c "print('yes' if $tail <= 0.2 else 'no')")
    echo "| $what | $object | $interp/$drawn_reflect | $pixels | $mean | $tail | $mean_ok | $tail_ok |"
}

{
    echo "What the default bound (FLIP mean <= 0.02 and 99th percentile <= 0.2, over each object's own pixels) says of"
    echo "the faults a viewer sees first, by \`docs/live/tail.sh\` at $size on $("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p'),"
    echo "revision $(git rev-parse --short HEAD). Each row is the object drawn with one fault against the exact"
    echo "reference of the scene as declared (Blinn-Phong):"
    echo
    echo "| fault | object | drawn | pixels | mean | p99 | mean <= 0.02 | p99 <= 0.2 |"
    echo "|---|---|---|---|---|---|---|---|"
    row "none (as declared, 48 segments)" declared declared phong blinn-phong sphere
    row "none (256 segments)" fine fine phong blinn-phong sphere
    row "highlight lost (drawn matte)" declared declared phong lambert sphere
    row "sharp highlight (m_shi 400) lost" sharp sharp phong lambert sphere
    row "sharper highlight (m_shi 800) lost" sharper sharper phong lambert sphere
    row "highlight smeared (Gouraud, 16 segments)" coarse16 coarse16 gouraud blinn-phong sphere
    row "facets on the silhouette (8 segments)" coarse8 coarse8 phong blinn-phong sphere
    row "facets on the silhouette (24 segments)" coarse24 coarse24 phong blinn-phong sphere
    row "facets on the silhouette (32 segments)" coarse32 coarse32 phong blinn-phong sphere
    row "the blue light dropped" declared unlit phong blinn-phong sphere
    row "none (the checker sphere, 256 segments)" textured textured phong blinn-phong "checker sphere"
    row "texture lost" textured plain phong blinn-phong "checker sphere"
    echo
    echo "The last two columns say which statistic each row passes; the bound holds only where both say yes. A fault"
    echo "that covers a few per cent of an object's pixels (a small highlight lost, a coarse silhouette) moves its mean"
    echo "little and its worst pixels to near FLIP's largest value, 1: the tail is what sees it. The error models"
    echo "(docs/live/models.md) show the predicted mean and tail of the planner's choice at every fitted size."
} > "$out"
cat "$out"
