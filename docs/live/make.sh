#!/usr/bin/env bash
# Live planning, measured: the default scene's error models fitted (the standard ladder) and checked on held-back
# views (`shadelab error-model --check`, writing docs/live/models.json and models.md), then the demo with
# `--auto 0.02` on those models, zoomed out of the scene in two steps and back in past where it started, each
# step settled (view 0's FLIP against the tolerance and each object's measured share of it beside its
# prediction) and the all-finest baseline timed in the same frames (docs/live/zoom.md); and the README's
# screenshot (docs/live/planning.png, by docs/live/planning.txt). Run from the repository root after `cargo build
# --release` (SHADELAB names another binary); needs an X display or xvfb-run. Takes about ten minutes on 2 cores.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
root="$(pwd)"
out="$(realpath docs/live)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
x=(xvfb-run -a -s "-screen 0 1280x1024x24")
if [ -n "${DISPLAY:-}" ]; then x=(); fi
models="$work/models"
"$bin" error-model --check --cache "$models" --out "$out/models.json" > /dev/null
cd "$work"
printf 'frames 40\nsettle\nzoom -8\nframes 40\nsettle\nzoom -8\nframes 40\nsettle\nzoom 22\nframes 40\nsettle\nquit\n' > zoom.txt
summary=$("${x[@]}" "$bin" demo --auto 0.02 --model-cache "$models" --size 1024x768 --script zoom.txt 2>/dev/null)
device=$("$bin" devices | sed -n '1s/^0: \(.*\) \[.*$/\1/p')
{
    echo "\`demo --auto 0.02\` on the default scene at 1024x768 on $device, by \`docs/live/make.sh\`: the camera"
    echo "zoomed out in two steps (\`zoom -8\` each), then in past where it started (\`zoom 22\`), each step settled."
    echo "Per step, each object's choice at its projected size (the diameter of its bounding sphere on screen), its"
    echo "predicted and measured share of view 0's mean FLIP, and the view's FLIP against the tolerance:"
    echo
    echo "| step | object | choice | size | predicted share | measured share |"
    echo "|---|---|---|---|---|---|"
    awk '
        /^plan: view 0 FLIP / { step++; flip[step] = $5; gsub(",", "", flip[step]); verdict[step] = $6 }
        /^plan: [^ ]+ [a-z]+\/[a-z-]+/ && / predicted / && !/ ended at / {
            line = $0; sub(/^plan: /, "", line)
            split(line, parts, ": predicted ")
            head = parts[1]; n = split(head, w, " ")
            at = index(head, " at "); what = substr(head, 1, at - 1); size = substr(head, at + 4)
            obj = w[1]; choice = substr(what, length(obj) + 2)
            split(parts[2], p, ", measured "); measured = p[2]; sub(/ of the view.*/, "", measured)
            printf "| %d | %s | %s | %s | %s | %s |\n", step, obj, choice, size, p[1], measured
        }
        END {
            print ""
            print "| step | view 0 FLIP | tolerance 0.02 |"
            print "|---|---|---|"
            for (i = 1; i <= step; i++) printf "| %d | %s | %s |\n", i, flip[i], verdict[i]
        }' <<< "$summary"
    echo
    sed -n 's/^live planning: \(.*\)/Measured GPU time: \1./p' <<< "$summary"
} > "$out/zoom.md"
cd "$root"
"${x[@]}" "$bin" demo --auto 0.02 --model-cache "$models" --size 1100x640 --script docs/live/planning.txt > /dev/null 2>&1
cat "$out/models.md" "$out/zoom.md"
