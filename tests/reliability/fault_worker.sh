#!/bin/sh
# A stand-in for jamlab-worker in the reliability tests: same command line, same files
# (result.json written atomically, a heartbeat file while it "runs"), with results that follow
# the paper's power laws above phi_c = 0.64, so bisections converge and scaling fits have data.
#
# FAULT_PLAN injects faults: space-separated PHI:ATTEMPT:MODE entries, e.g.
# "0.62:1:hang 0.63:*:exit4". The attempt number comes from the --out directory (attempt-N).
# Modes: hang (sleeps with no heartbeat), selfkill (SIGKILL mid-run), exit4 (internal error),
# exit1 (an unexpected exit code), truncated (half a result.json, exit 0), corrupt (garbage,
# exit 0), inf (a pressure of 1e999, exit 0), nan (a "NaN" token, exit 0).
# FAULT_LEDGER: a file that gets one line "<cksum of job.json> <out dir>" for every run that
# completed (wrote a valid result.json): a job run twice to completion shows up twice.
# FAULT_SLEEP: seconds of "work" (default 0.2).
set -e
if [ "$1" = validate ]; then exit 0; fi
[ "$1" = run ] || exit 2
job=$2
out=$4
phi=$(sed -n 's/.*"phi": *\([0-9.eE+-]*\).*/\1/p' "$job" | head -n 1)
attempt=${out##*attempt-}
mode=ok
for entry in ${FAULT_PLAN:-}; do
  p=${entry%%:*}; rest=${entry#*:}; a=${rest%%:*}; m=${rest#*:}
  if [ "$p" = "$phi" ] && { [ "$a" = "*" ] || [ "$a" = "$attempt" ]; }; then mode=$m; fi
done
echo "beat 0 step 0 phase start" > "$out/heartbeat"
if [ "$mode" = hang ]; then exec sleep 600; fi
i=0
steps=$(awk "BEGIN { printf \"%d\", ${FAULT_SLEEP:-0.2} / 0.05 }")
while [ "$i" -lt "$steps" ]; do
  sleep 0.05
  i=$((i + 1))
  echo "beat $i step $((i * 100)) phase run" > "$out/heartbeat.tmp"
  mv "$out/heartbeat.tmp" "$out/heartbeat"
  if [ "$mode" = selfkill ] && [ "$i" -ge $((steps / 2)) ]; then kill -9 $$; fi
done
case "$mode" in
  exit4) echo "internal error: injected" >&2; exit 4 ;;
  exit1) echo "injected exit 1" >&2; exit 1 ;;
  truncated) printf '{"status": "converged", "classification": "jammed", "phi": 0.6' > "$out/result.json"; exit 0 ;;
  corrupt) printf 'this is not JSON\n\001\002' > "$out/result.json"; exit 0 ;;
  inf) printf '{"status": "converged", "classification": "jammed", "phi": %s, "pressure": 1e999, "z": 6, "steps": 10}\n' "$phi" > "$out/result.json"; exit 0 ;;
  nan) printf '{"status": "converged", "classification": "jammed", "phi": %s, "pressure": NaN, "z": 6, "steps": 10}\n' "$phi" > "$out/result.json"; exit 0 ;;
esac
awk -v phi="$phi" 'BEGIN {
  d = phi - 0.64
  if (d > 0) { cls = "jammed"; p = 2.0e4 * d ^ 1.5; z = 6 + 7 * d ^ 0.5; f = 0.02 }
  else { cls = "unjammed"; p = 0; z = 2; f = 0.6 }
  printf "{\"status\": \"converged\", \"classification\": \"%s\", \"phi\": %.10g, \"pressure\": %.10g, \"z\": %.10g, \"floater_fraction\": %g, \"steps\": 1000, \"wall_time\": 0.2, \"engine_version\": \"0.1.0\", \"git_commit\": \"fault-worker\"}\n", cls, phi, p, z, f
}' > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
if [ -n "${FAULT_LEDGER:-}" ]; then
  echo "$(cksum < "$job" | cut -d' ' -f1) $out" >> "$FAULT_LEDGER"
fi
