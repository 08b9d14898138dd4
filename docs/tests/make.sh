#!/usr/bin/env bash
# The test suite's times as a newcomer meets them: a fresh clone of this revision as committed, an empty target
# folder, no display (the tests start their own X server), CI=true (a missing device fails). Times `cargo test
# --locked --no-run` (the build), then `cargo test --locked` (every test, as CI runs them), then touching one
# source file and editing one message, each followed by `cargo test --locked --no-run`. Writes
# docs/tests/times.md. Run from the repository root, after ./scripts/install-system-deps.sh; takes about fifteen
# minutes on 2 cores.
set -euo pipefail
root="$(pwd)"
revision="$(git rev-parse --short=12 HEAD)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
git clone -q "$root" "$work/clone"
export CARGO_TARGET_DIR="$work/target" CI=true
unset DISPLAY WAYLAND_DISPLAY
cd "$work/clone"

now() { date +%s.%N; }
# Runs the command, its output to $work/log (shown if it fails); prints its wall time in seconds.
timed() {
    local start
    start="$(now)"
    "$@" > "$work/log" 2>&1 || { cat "$work/log" >&2; echo "failed: $*" >&2; exit 1; }
    python3 -c 'import sys; print(f"{float(sys.argv[2]) - float(sys.argv[1]):.0f}")' "$start" "$(now)"
}
build="$(timed cargo test --locked --no-run)"
tests="$(timed cargo test --locked)"
cp "$work/log" "$work/tests.log"
touch src/model/scene/framing.rs
touched="$(timed cargo test --locked --no-run)"
edited_file=src/model/scene/framing.rs
grep -q "all its vertices are one point" "$edited_file" || { echo "$edited_file: the message to edit is gone" >&2; exit 1; }
sed -i 's/all its vertices are one point/all its vertices are a single point/' "$edited_file"
edited="$(timed cargo test --locked --no-run)"
size="$(du -sh "$CARGO_TARGET_DIR" | cut -f1)"

python3 - "$work/tests.log" "$revision" "$(nproc)" "$build" "$tests" "$touched" "$edited" "$size" > "$root/docs/tests/times.md" <<'PY'
import re, sys
log, revision, cores, build, tests, touched, edited, size = sys.argv[1:]
runs, binary = [], None
for line in open(log):
    if m := re.match(r"\s*Running (.+?)( \(|$)", line):
        binary = m.group(1).strip()
    elif m := re.match(r"\s*Doc-tests (.+)$", line):
        binary = f"doc-tests {m.group(1).strip()}"
    elif m := re.match(r"test result: ok\. (\d+) passed; (\d+) failed; (\d+) ignored.*finished in ([\d.]+)s", line):
        runs.append((binary, int(m.group(1)), float(m.group(4))))
total = sum(n for _, n, _ in runs)
print(f"`docs/tests/make.sh`: a fresh clone of revision {revision}, an empty target folder, `CI=true`, no display,")
print(f"on {cores} cores.")
print()
print("| step | seconds |")
print("|---|---|")
print(f"| `cargo test --locked --no-run` (the build) | {build} |")
print(f"| `cargo test --locked` ({total} tests) | {tests} |")
print(f"| the two together | {int(build) + int(tests)} |")
print(f"| touch one source file, then `--no-run` | {touched} |")
print(f"| edit one message, then `--no-run` | {edited} |")
print()
print(f"The target folder after them: {size}. Each test binary's own time (libtest's):")
print()
print("| binary | tests | seconds |")
print("|---|---|---|")
for name, n, secs in runs:
    print(f"| {name} | {n} | {secs:.0f} |")
PY
cat "$root/docs/tests/times.md"
