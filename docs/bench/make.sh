#!/usr/bin/env bash
# The benchmark's committed tables and its regression guard. Builds BASE (default HEAD: run this before
# committing a shader or pass change, so the baseline is the revision before it) in a temporary worktree, then
# times BASE's binary and this tree's in ROUNDS alternating rounds of `shadelab bench --only draw` on the default
# scene (both encodes), each round's new run `--compare`d against the base run just before it. Writes
# docs/bench/baseline.json (BASE's last run), docs/bench/bench.{json,csv,md} (this tree's last run; the README
# includes bench.md), docs/bench/compare.md (per row: both medians and the median over the rounds of now/base)
# and docs/bench/sources.txt, the digest of what the timings depend on (tests/bench_guard.rs fails when the
# shaders, the pass or the timing loop change without this being run again). Run from the repository root after
# `cargo build --release` (SHADELAB names another binary). ROUNDS (default 3) and FRAMES (60) as arguments after
# BASE. Takes about ten minutes on 2 cores.
set -euo pipefail
base="${1:-HEAD}"
rounds="${2:-3}"
frames="${3:-60}"
root="$(pwd)"
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
base_revision="$(git rev-parse --short=12 "$base")"
work="$(mktemp -d)"
tree="$work/tree"
cleanup() {
    git -C "$root" worktree remove --force "$tree" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
git worktree add --detach "$tree" "$base" >/dev/null 2>&1
# Its own target folder under the shared one, so this tree's binary is left as it is.
(cd "$tree" && CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}/bench-base" cargo build --release --quiet)
old="${CARGO_TARGET_DIR:-$root/target}/bench-base/release/shadelab"
sweep=(bench --frames "$frames" --only draw --validation off)
# A base from before `--encode` times the exact encode only (its rows compare with the new exact ones).
old_sweep=("${sweep[@]}")
if "$old" bench --help | grep -q -- '--encode'; then old_sweep+=(--encode exact,driver); fi
sweep+=(--encode exact,driver)
for r in $(seq "$rounds"); do
    "$old" "${old_sweep[@]}" --out "$work/base-$r" >/dev/null 2>&1
    "$bin" "${sweep[@]}" --out "$work/new-$r" --compare "$work/base-$r/bench.json" > "$work/compare-$r.txt" 2>&1
done
cp "$work/base-$rounds/bench.json" docs/bench/baseline.json
cp "$work/new-$rounds/bench.json" "$work/new-$rounds/bench.csv" "$work/new-$rounds/bench.md" docs/bench/
python3 - "$work" "$rounds" "$base_revision" > docs/bench/compare.md <<'PY'
import json, statistics, sys
work, rounds, base = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rows(path):
    d = json.load(open(path))
    return d["meta"], {(r["variant"], r["build"], r.get("encode", "exact"), r["tessellation"], r["width"], r["height"]): r["gpu_median_ms"] for r in d["rows"]}
ratios = {}
for r in range(1, rounds + 1):
    _, old = rows(f"{work}/base-{r}/bench.json")
    meta, new = rows(f"{work}/new-{r}/bench.json")
    for k in new:
        if k in old:
            ratios.setdefault(k, []).append(new[k] / old[k])
_, old = rows(f"{work}/base-{rounds}/bench.json")
print(f"`docs/bench/make.sh`: `shadelab bench --only draw --encode exact,driver` on the default scene, revision")
print(f"{meta['git_revision']} against the baseline {base} (docs/bench/baseline.json), {rounds} alternating rounds of")
print(f"{meta['frames']} frames on {meta['cpu']}; the last round's medians in ms, and the median over the rounds of")
print("now / base (`bench --compare` prints each round's).")
print()
print("| variant | build | encode | size | base ms | now ms | now / base |")
print("|---|---|---|---|---|---|---|")
for k in sorted(ratios, key=lambda k: (k[2], k[1], k[0])):
    print(f"| {k[0]} | {k[1]} | {k[2]} | {k[4]} × {k[5]} | {old[k]:.2f} | {new[k]:.2f} | {statistics.median(ratios[k]):.3f} |")
PY
scripts/bench-sources.sh > docs/bench/sources.txt
cat docs/bench/compare.md
