#!/usr/bin/env bash
# Support strategies against physics: piles from `pileplan sim pile` (4-15 objects, every kind,
# kind and size drawn from the seed), their removal truth from `pileplan sim truth`, and
# `pileplan eval --table` over all of them (all seven strategies, eq included).
#   scripts/support_accuracy.sh [FIRST_SEED [COUNT [DIR]]]   defaults: 1000 300 build/accuracy
# Piles and truths already in DIR are kept (the run resumes); the table goes to DIR/table.txt
# and DIR/table.json, means per kind to stdout.
set -euo pipefail
cd "$(dirname "$0")/.."
first=${1:-1000} count=${2:-300} dir=${3:-build/accuracy}
pileplan=${PILEPLAN:-build/src/pileplan}
[ -x "$pileplan" ] || { echo "no $pileplan: build first (cmake --build build)" >&2; exit 1; }
mkdir -p "$dir"
kinds=(random random random stack tower lean overhang tent)
for ((s = first; s < first + count; s++)); do
  k=${kinds[$((s % 8))]} n=$((4 + (s * 7) % 12))
  # The hand-shaped kinds build fewer objects: a size beyond theirs is folded back.
  case $k in
    overhang | lean) [ "$n" -le 9 ] || n=$((4 + n % 6)) ;;
    tent) [ "$n" -le 8 ] || n=$((4 + n % 5)) ;;
  esac
  [ -f "$dir/p$s.truth.json" ] && continue
  "$pileplan" sim pile --seed "$s" --objects "$n" --kind "$k" -o "$dir/p$s.json" 2>"$dir/p$s.err" ||
    { echo "seed $s: no pile ($(tail -1 "$dir/p$s.err"))" >&2; continue; }
  "$pileplan" sim truth "$dir/p$s.json" -o "$dir/p$s.truth.json" 2>>"$dir/p$s.err" ||
    { echo "seed $s: no truth ($(tail -1 "$dir/p$s.err"))" >&2; rm -f "$dir/p$s.json"; }
done
"$pileplan" eval --table "$dir" > "$dir/table.txt"
"$pileplan" eval --table "$dir" --format json > "$dir/table.json"
python3 - "$dir/table.json" <<'PY'
import collections, json, sys
t = json.load(open(sys.argv[1]))
kinds = ["random", "random", "random", "stack", "tower", "lean", "overhang", "tent"]
kind_of = [kinds[int(s[1:]) % 8] for s in t["scenes"]]
count = collections.Counter(kind_of)
print(f"{len(kind_of)} piles: " + ", ".join(f"{k} {count[k]}" for k in sorted(count)))
print(f"{'strategy':10s} {'precision':>9s} {'recall':>7s}  per kind (precision/recall)")
for name, v in t["strategies"].items():
    per = collections.defaultdict(list)
    for k, p, r in zip(kind_of, v["precision"], v["recall"]):
        per[k].append((p, r))
    cells = " ".join(f"{k} {sum(p for p, _ in l) / len(l):.2f}/{sum(r for _, r in l) / len(l):.2f}"
                     for k, l in sorted(per.items()))
    print(f"{name:10s} {v['mean_precision']:9.3f} {v['mean_recall']:7.3f}  {cells}")
PY
