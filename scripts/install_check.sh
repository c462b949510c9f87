#!/usr/bin/env bash
# The installed package works for a consumer: installs build/ into a temporary prefix, builds
# examples/embed against it with find_package(pileplan) and runs both programs. Catches a
# header missing from the install, a target that is not exported, a dependency that the config
# file forgets. Run by scripts/test.sh after the Release tests; exits non-zero on any failure.
#   scripts/install_check.sh [BUILD_DIR]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
log="$PWD/build/logs/install-check.log"
mkdir -p "$(dirname "$log")"
: >"$log"

step() {
  local what="$1"; shift
  if ! "$@" >>"$log" 2>&1; then
    echo "install check: failed: $what; the end of $log:" >&2
    tail -n 30 "$log" >&2
    exit 1
  fi
}

echo "install check: cmake --install $build --prefix <tmp>"
step "install" cmake --install "$build" --prefix "$tmp/prefix"
echo "install check: building examples/embed against it (find_package(pileplan))"
step "configure examples/embed" cmake -S examples/embed -B "$tmp/embed" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix"
step "build examples/embed" cmake --build "$tmp/embed" -j2

# The installed programs: pileplan plans PDDL itself and hands scene commands to pileplan-scene.
echo "install check: <tmp>/bin/pileplan plan (PDDL) and support (handed to pileplan-scene)"
step "installed pileplan plan" "$tmp/prefix/bin/pileplan" plan \
  --domain tests/data/pddl/ipc/blocks/domain.pddl --problem tests/data/pddl/ipc/blocks/probBLOCKS-4-0.pddl
step "installed pileplan support" "$tmp/prefix/bin/pileplan" support examples/scenes/fig1_coffee_filters.json
echo "install check: plan_pddl on blocks probBLOCKS-4-0"
plan=$("$tmp/embed/plan_pddl" tests/data/pddl/ipc/blocks/domain.pddl \
  tests/data/pddl/ipc/blocks/probBLOCKS-4-0.pddl 2>>"$log")
echo "$plan" | sed 's/^/  /'
echo "$plan" | grep -q '^(' || { echo "install check: plan_pddl printed no plan" >&2; exit 1; }

echo "install check: support_graph on examples/scenes/fig1_coffee_filters.json"
graph=$("$tmp/embed/support_graph" examples/scenes/fig1_coffee_filters.json 2>>"$log")
echo "$graph" | sed 's/^/  /'
echo "$graph" | grep -q 'filters' || { echo "install check: support_graph printed no graph" >&2; exit 1; }
# The Python package, where the build has it: imported from the prefix, not from the build tree.
pydir=$(sed -n 's/^PILEPLAN_PYTHON_INSTALL_DIR:STRING=//p' "$build/CMakeCache.txt")
python=$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [ -n "$pydir" ] && [ -d "$tmp/prefix/$pydir/pileplan" ]; then
  echo "install check: import pileplan from <tmp>/$pydir, plan Fig. 1"
  root=$PWD
  out=$(cd "$tmp" && PYTHONPATH="$tmp/prefix/$pydir" "$python" -c "
import pileplan, sys
assert pileplan.__file__.startswith('$tmp/prefix'), pileplan.__file__
p = pileplan.plan_scene('$root/domains/pile.pddl', '$root/examples/scenes/fig1_coffee_filters.json',
                        '$root/examples/robots/armar3_upper_body.urdf', clear=True)
print(p, [s.ipc for s in p.steps if s.safe])
sys.exit(0 if p.solved and any(s.safe for s in p.steps) else 1)
" 2>>"$log") || { echo "install check: the installed Python package failed; see $log" >&2; exit 1; }
  echo "$out" | sed 's/^/  /'
fi
echo "install check: passed"
