#!/usr/bin/env bash
# How soon live planning has its error models: the default scene's fitted by `shadelab error-model --cache none`
# (three runs; with SHADELAB_OLD naming an earlier build, its runs interleaved with these, so the ratio is of one
# machine at one time), and the 27-table parts scene (assets/scenes/parts.toml) opened in the demo with
# `--auto 0.02` and no cache, as a user would, each table's model as it became ready — fitted, or shared with a
# table of the same mesh and material lit alike. Writes docs/live/fit-speed.md. Run from the repository root after
# `cargo build --release` (SHADELAB names another binary); needs an X display or xvfb-run. About five minutes on
# 2 cores (twice that with SHADELAB_OLD, whose parts scene is also opened, right after this build's).
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
root="$(pwd)"
old="${SHADELAB_OLD:+$(realpath "$SHADELAB_OLD")}"
out="$(realpath docs/live)/fit-speed.md"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
x=(xvfb-run -a -s "-screen 0 1280x1024x24")
if [ -n "${DISPLAY:-}" ]; then x=(); fi
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p')

# fitted BINARY LABEL RUN: one error-model run of the default scene, a line "LABEL RUN OBJECT SECONDS" per object.
fitted() {
    "$1" error-model --cache none | sed -n "s/^\([^ ].*\) (against .* fitted in \([0-9.]*\) s;.*/$2 $3 \1 \2/p"
}
for run in 1 2 3; do
    fitted "$bin" new "$run" >> "$work/default.txt"
    if [ -n "$old" ]; then fitted "$old" old "$run" >> "$work/default.txt"; fi
done
# After the models, frames enough for the planned frame's time against the all-finest one (timed every 30th).
printf 'settle\nframes 700\nquit\n' > "$work/settle.txt"
# parts BINARY OUT: the parts scene planned live, as a user opens it.
parts() {
    (cd "$work" && "${x[@]}" "$1" demo --scene "$root/assets/scenes/parts.toml" --auto 0.02 --model-cache none \
        --size 800x600 --labels off --script settle.txt 2> /dev/null) > "$2"
}
parts "$bin" "$work/parts.txt"
if [ -n "$old" ]; then parts "$old" "$work/parts-old.txt"; else : > "$work/parts-old.txt"; fi

python3 - "$work/default.txt" "$work/parts.txt" "$work/parts-old.txt" "$device" "$(git rev-parse --short HEAD)" "${old:+yes}" > "$out" <<'EOF'
import re, statistics, sys
default, parts, parts_old = open(sys.argv[1]).read().split("\n"), open(sys.argv[2]).read(), open(sys.argv[3]).read()
device, revision, with_old = sys.argv[4:7]
runs = {}
for line in filter(None, default):
    label, run, *name, seconds = line.split()
    runs.setdefault(label, {}).setdefault(int(run), {})[" ".join(name)] = float(seconds)
print(f"Fitting on {device}, by `docs/live/fit-speed.sh` (revision {revision}).\n")
print("The default scene's error models, `shadelab error-model --cache none` (the standard fit: five sizes, two "
      "directions), three runs" + (", each beside a run of the build before this work, interleaved" if with_old else "")
      + ":\n")
objects = list(runs["new"][1])
labels = ["new"] + (["old"] if with_old else [])
print("| run | " + " | ".join(f"{o} (s)" for o in objects) + " | both (s) |" + (" old both (s) | old / new |" if with_old else ""))
print("|---" * (len(objects) + 2 + (2 if with_old else 0)) + "|")
totals = {label: [] for label in labels}
for run in sorted(runs["new"]):
    row = runs["new"][run]
    total = sum(row.values())
    totals["new"].append(total)
    cells = [f"{row[o]:.1f}" for o in objects] + [f"{total:.1f}"]
    if with_old:
        old_total = sum(runs["old"][run].values())
        totals["old"].append(old_total)
        cells += [f"{old_total:.1f}", f"{old_total / total:.1f}"]
    print(f"| {run} | " + " | ".join(cells) + " |")
median = statistics.median(totals["new"])
print(f"\nMedian of the runs: **{median:.1f} s** for the default scene" + (
    f", {statistics.median(totals['old']):.1f} s before (median ratio "
    f"{statistics.median(o / n for o, n in zip(totals['old'], totals['new'])):.1f})." if with_old else "."))
ready = r"planning: (.+)'s error model ready ([0-9.]+) s after planning began \((.+?); (\d+) of (\d+) tables\)"
rows = re.findall(ready, parts)
print(f"\nThe 27 tables of `assets/scenes/parts.toml` opened with `demo --auto 0.02 --model-cache none` at 800x600, the "
      "window redrawing its still views four times a second meanwhile; the largest on screen first. Each table's model as it became ready:\n")
print("| table | ready after (s) | how | tables ready |\n|---|---|---|---|")
for name, after, how, k, n in rows:
    how = "shared: " + how if how.startswith("another") else how
    print(f"| {name} | {after} | {how} | {k} of {n} |")
fits = sum(1 for r in rows if r[2].startswith("fitted"))
if rows:
    print(f"\n{fits} fits for {len(rows)} tables; the largest four ready after {rows[min(3, len(rows) - 1)][1]} s, "
          f"all after {rows[-1][1]} s.")
old_rows = re.findall(ready, parts_old)
if rows and old_rows:
    print(f"\nThe build before this work, run right after: the largest four ready after "
          f"{old_rows[min(3, len(old_rows) - 1)][1]} s, all after {old_rows[-1][1]} s.")
for line in parts.splitlines():
    if line.startswith("live planning: "):
        print("\nSettled: " + line[len("live planning: "):] + ".")
        break
EOF
echo "wrote $out"
