#!/usr/bin/env bash
# lama with Zhu-Givan and with RHW landmarks on the IPC domains, the two runs of a problem one
# after the other (so both see the same load), every plan checked with `pileplan validate`.
# Prints one tab-separated row per run: domain, problem, landmarks, exit code (99: invalid
# plan), wall seconds, plan length, expansions. Not a test: it takes many minutes.
#
#   scripts/bench_landmarks.sh [TIME_LIMIT_SECONDS]      (default 30 s)
#
# Environment: PILEPLAN (default build/src/pileplan), IPC_DIR (default tests/data/pddl/ipc;
# for every problem, a folder with the full IPC domains, one folder per domain, e.g. the
# unpacked ipc-all archive), COUNT (problems per domain, default all), MEMORY_LIMIT (MB,
# default 4096).
set -uo pipefail

limit=${1:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${PILEPLAN:-$root/build/src/pileplan}
ipc=${IPC_DIR:-$root/tests/data/pddl/ipc}
mem=${MEMORY_LIMIT:-4096}
count=${COUNT:-all}
domains="blocks depot elevators-sat08-strips gripper logistics00 miconic miconic-simpleadl mprime satellite visitall-sat11-strips"

[ -x "$bin" ] || { echo "bench_landmarks: $bin not found (set PILEPLAN)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

printf 'domain\tproblem\tconfig\tstatus\twall_s\tlength\texpanded\n'
for d in $domains; do
  probs=$(find "$ipc/$d" -maxdepth 1 -name '*.pddl' ! -name 'domain*.pddl' -printf '%f\n' | sort -V)
  [ "$count" != all ] && probs=$(echo "$probs" | head -n "$count")
  for p in $probs; do
    dom="$ipc/$d/domain.pddl"
    [ -f "$ipc/$d/domain-$p" ] && dom="$ipc/$d/domain-$p"
    for lm in zg rhw; do
      rm -f "$tmp/plan" "$tmp/stats.json"
      start=$(date +%s.%N)
      "$bin" plan --domain "$dom" --problem "$ipc/$d/$p" --search "lama:landmarks=$lm" \
        --time-limit "$limit" --memory-limit "$mem" --plan-file "$tmp/plan" \
        --stats "$tmp/stats.json" >/dev/null 2>"$tmp/err"
      rc=$?
      end=$(date +%s.%N)
      if [ $rc -eq 0 ] && ! "$bin" validate "$dom" "$ipc/$d/$p" "$tmp/plan" >/dev/null 2>&1; then
        rc=99
      fi
      len=-
      exp=-
      [ $rc -eq 0 ] && len=$(grep -c '^(' "$tmp/plan")
      [ -f "$tmp/stats.json" ] &&
        exp=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("expanded","-"))' "$tmp/stats.json")
      printf '%s\t%s\t%s\t%s\t%.3f\t%s\t%s\n' "$d" "$p" "$lm" "$rc" "$(echo "$end - $start" | bc)" "$len" "$exp"
    done
  done
done
