#!/usr/bin/env bash
# Plans the first ten problems of each IPC domain in tests/data/pddl/ipc and prints a table:
# domain, problem, solved, time, plan length, cost, expansions. Not a test: it takes minutes.
#
#   scripts/bench_ipc.sh [TIME_LIMIT_SECONDS] [SEARCH]     (defaults: 30 s, the default search)
#
# Environment: PILEPLAN (the program, default build/src/pileplan), IPC_DIR, MEMORY_LIMIT (MB),
# COUNT (problems per domain, default 10; "all" for every one: unpack
# tests/data/pddl/ipc-all.tar.xz and point IPC_DIR at its ipc/ folder), VALIDATE=1 (check every
# plan found with `pileplan validate`; a plan that fails is reported "invalid", not solved).
set -euo pipefail

limit=${1:-30}
search=${2:-}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${PILEPLAN:-$root/build/src/pileplan}
ipc=${IPC_DIR:-$root/tests/data/pddl/ipc}
mem=${MEMORY_LIMIT:-4096}
count=${COUNT:-10}
validate=${VALIDATE:-0}
domains="blocks depot elevators-sat08-strips gripper logistics00 miconic miconic-simpleadl mprime satellite visitall-sat11-strips"

[ -x "$bin" ] || { echo "bench_ipc: $bin not found (set PILEPLAN)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# "First ten" in the collection's natural order (sort -V: s2 before s10, p01 before p10).
first_problems() {
  if [ "$count" = all ]; then
    find "$1" -maxdepth 1 -name '*.pddl' ! -name 'domain*.pddl' -printf '%f\n' | sort -V
  else
    find "$1" -maxdepth 1 -name '*.pddl' ! -name 'domain*.pddl' -printf '%f\n' | sort -V | head -n "$count"
  fi
}

printf '%-24s %-22s %-7s %9s %6s %8s %10s\n' domain problem solved time_s length cost expanded
solved=0
total=0
for d in $domains; do
  for p in $(first_problems "$ipc/$d"); do
    dom="$ipc/$d/domain.pddl"
    [ -f "$ipc/$d/domain-$p" ] && dom="$ipc/$d/domain-$p"
    start=$(date +%s.%N)
    set +e
    "$bin" plan --domain "$dom" --problem "$ipc/$d/$p" ${search:+--search "$search"} --time-limit "$limit" \
      --memory-limit "$mem" --plan-file "$tmp/plan" --stats "$tmp/stats.json" >/dev/null 2>"$tmp/err"
    rc=$?
    set -e
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc)
    total=$((total + 1))
    if [ $rc -eq 0 ] && [ "$validate" = 1 ] &&
      ! "$bin" validate "$dom" "$ipc/$d/$p" "$tmp/plan" >/dev/null 2>&1; then
      rc=99
    fi
    case $rc in
      0) status=yes; solved=$((solved + 1)) ;;
      10) status=unsolv ;;
      12) status=time ;;
      13) status=memory ;;
      99) status=invalid ;;
      *) status="rc$rc" ;;
    esac
    len=-; cost=-; exp=-
    if [ -f "$tmp/stats.json" ]; then
      exp=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("expanded","-"))' "$tmp/stats.json")
      if [ $rc -eq 0 ]; then
        len=$(grep -c '^(' "$tmp/plan" || true)
        cost=$(sed -n 's/^; cost = \([0-9]*\).*/\1/p' "$tmp/plan")
      fi
    fi
    printf '%-24s %-22s %-7s %9.3f %6s %8s %10s\n' "$d" "$p" "$status" "$t" "$len" "$cost" "$exp"
    rm -f "$tmp/plan" "$tmp/stats.json"
  done
done
echo "solved $solved of $total (time limit ${limit} s, search ${search:-default})"
