#!/usr/bin/env bash
# Re-makes the README's images with the release binary: run from the repository root after `cargo build --release`.
set -euo pipefail
bin="${SHADELAB:-target/release/shadelab}"
"$bin" render --size 640x480 --out docs/images/default.png
for reflect in lambert phong blinn-phong cook-torrance schlick; do
    "$bin" render --size 320x240 --interp phong --reflect "$reflect" --out "docs/images/phong-$reflect.png"
done
for interp in flat gouraud; do
    "$bin" render --size 320x240 --interp "$interp" --reflect phong --out "docs/images/$interp-phong.png"
done
