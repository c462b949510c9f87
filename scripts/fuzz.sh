#!/usr/bin/env bash
# Builds one libFuzzer target (clang, -fsanitize=fuzzer,address,undefined, in build-fuzz/) and
# runs it for SECONDS (default 60). See docs/fuzzing.md.
#
#   scripts/fuzz.sh --list              the targets
#   scripts/fuzz.sh TARGET [SECONDS]    build and fuzz TARGET; extra libFuzzer flags in FUZZ_ARGS
#   scripts/fuzz.sh --build-only TARGET build, generate the seed corpus, do not run
#   FUZZ_NO_BUILD=1 scripts/fuzz.sh ... run the binary as built (e.g. while another run builds)
#
# Run from anywhere; paths are relative to the repository root. New corpus entries go to
# build-fuzz/corpus/TARGET, crashes/leaks/timeouts to build-fuzz/artifacts/TARGET/.
set -euo pipefail
cd "$(dirname "$0")/.."

TARGETS=(pddl scene plan support_graph force_trace point_cloud)
IPC_PDDL=tests/data/pddl/ipc
SEP=$'\n%%%%\n'

usage() {
  echo "usage: scripts/fuzz.sh --list | [--build-only] TARGET [SECONDS]" >&2
  exit 2
}
[[ $# -ge 1 ]] || usage
if [[ $1 == --list ]]; then
  printf '%s\n' "${TARGETS[@]}"
  exit 0
fi
build_only=0
if [[ $1 == --build-only ]]; then
  build_only=1
  shift
  [[ $# -ge 1 ]] || usage
fi
target=$1
seconds=${2:-60}
known=0
for t in "${TARGETS[@]}"; do [[ $t == "$target" ]] && known=1; done
if [[ $known == 0 ]]; then
  echo "fuzz.sh: unknown target '$target' (scripts/fuzz.sh --list)" >&2
  exit 2
fi

if [[ ! -f build-fuzz/CMakeCache.txt ]]; then
  cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPILEPLAN_FUZZ=ON -DPILEPLAN_BUILD_BENCHMARKS=OFF
fi
if [[ -z ${FUZZ_NO_BUILD:-} ]]; then
  cmake --build build-fuzz -j"${FUZZ_BUILD_JOBS:-2}" --target "fuzz_$target"
fi

# Seed corpus: the committed seeds plus inputs made from examples/, domains/ and tests/data.
seeds=build-fuzz/seeds/$target
rm -rf "$seeds"
mkdir -p "$seeds" "build-fuzz/corpus/$target" "build-fuzz/artifacts/$target"
cp tests/fuzz/corpus/"$target"/* "$seeds"/ 2>/dev/null || true
cp tests/fuzz/regressions/"$target"/* "$seeds"/ 2>/dev/null || true

# The two smallest problems of every IPC folder, each joined to its domain.
pddl_pairs() {
  local dir prob dom
  [[ -d $IPC_PDDL ]] || return 0
  for dir in "$IPC_PDDL"/*/; do
    # shellcheck disable=SC2012
    for prob in $(ls -S -r "$dir" | grep -v '^domain' | head -2); do
      dom=$dir/domain.pddl
      [[ -f $dir/domain-$prob ]] && dom=$dir/domain-$prob
      [[ -f $dom ]] || continue
      echo "$dom $dir/$prob"
    done
  done
  echo "domains/pile.pddl examples/problems/fig1_certain_edges.pddl"
}

case $target in
  pddl)
    while read -r dom prob; do
      name=$(basename "$(dirname "$prob")")_$(basename "$prob" .pddl)
      { cat "$dom"; printf '%s' "$SEP"; cat "$prob"; } >"$seeds/$name"
      cp "$dom" "$seeds/domain_only_$(basename "$(dirname "$prob")")"
    done < <(pddl_pairs)
    dict=tests/fuzz/pddl.dict
    ;;
  plan)
    dict=tests/fuzz/pddl.dict
    ;;
  scene)
    cp examples/scenes/*.json "$seeds"/
    rm -f "$seeds"/*.truth.json
    dict=tests/fuzz/json.dict
    ;;
  support_graph)
    dict=tests/fuzz/json.dict
    ;;
  force_trace)
    dict=
    ;;
  point_cloud)
    dict=
    ;;
esac

[[ $build_only == 1 ]] && exit 0

args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384
  -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$target/")
[[ -n $dict ]] && args+=(-dict="$dict")
# shellcheck disable=SC2086
exec "build-fuzz/tests/fuzz/fuzz_$target" "${args[@]}" ${FUZZ_ARGS:-} \
  "build-fuzz/corpus/$target" "$seeds"
