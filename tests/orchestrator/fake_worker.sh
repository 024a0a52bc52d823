#!/bin/sh
# A stand-in for jamlab-worker in the local-executor tests: same command line, same files.
# `validate` rejects any job mentioning "bogus". `run` behaviour from the job's protocol.phi: 0.66 -> exit 4, 0.67 -> runs "forever"; otherwise
# sleeps FAKE_WORKER_SLEEP seconds and writes result.json atomically (jammed above 0.64).
# SIGUSR1 (the orchestrator's "checkpoint and stop") ends it as the real worker ends: a
# result.json with status yielded and exit 5, once the current sleep is over.
set -e
if [ "$1" = validate ]; then
  if grep -q bogus "$2"; then echo 'bad input: scene.force_law: "bogus": unknown force law' >&2; exit 2; fi
  exit 0
fi
[ "$1" = run ] || exit 2
job=$2
out=$4
trap 'printf "{\"status\": \"yielded\", \"message\": \"SIGUSR1\", \"steps\": 5}\n" > "$out/result.json.tmp"; mv "$out/result.json.tmp" "$out/result.json"; exit 5' USR1
phi=$(sed -n 's/.*"phi": *\([0-9.eE+-]*\).*/\1/p' "$job" | head -n 1)
case "$phi" in
  0.66) echo "boom" >&2; exit 4 ;;
  0.67) sleep 600 ;;
esac
sleep "${FAKE_WORKER_SLEEP:-0.2}"
# FAKE_WORKER_UNJAMMED="A B": packings with A < phi < B relax unjammed (a contradiction
# when they lie above phi_c).
unj_lo=${FAKE_WORKER_UNJAMMED%% *}; unj_hi=${FAKE_WORKER_UNJAMMED##* }
if [ -n "$FAKE_WORKER_UNJAMMED" ] && awk "BEGIN { exit !($phi > $unj_lo && $phi < $unj_hi) }"; then
  cls=unjammed; p=0; z=2
elif awk "BEGIN { exit !($phi > 0.64) }"; then
  cls=jammed; p=$(awk "BEGIN { print 1e4 * ($phi - 0.64) }"); z=6.5
else
  cls=unjammed; p=0; z=2
fi
printf '{"status": "converged", "classification": "%s", "phi": %s, "pressure": %s, "z": %s, "steps": 10}\n' \
  "$cls" "$phi" "$p" "$z" > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
