#!/usr/bin/env bash
# Installs what is missing, builds pileplan (Release) and runs it on the paper's Fig. 1 scene:
# a box of coffee filters lying across a container that it may hold up from above.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
pileplan_ensure_deps
pileplan_configure_and_build build pileplan

pp=./build/src/pileplan
scene=examples/scenes/fig1_coffee_filters.json
out=build/demo
mkdir -p "$out"

echo "== Support graph of $scene (α10N + UD; red/uncertain: may hold up from above)"
$pp support "$scene"
$pp support "$scene" --format dot -o "$out/fig1_support.dot"
if $pp support "$scene" --format svg -o "$out/fig1_support.svg"; then
  echo "(graph picture: $out/fig1_support.svg)"
fi

echo
echo "== Support relations of every example scene against ground truth (paper Table I)"
$pp eval --table examples/scenes

echo
echo "== Bimanual IK: right hand above the filters, left hand securing the container"
$pp ik --robot examples/robots/armar3_upper_body.urdf --hip full \
  --left "0.48 0.12 0.96 1 0 0" --right "0.6 -0.03 1.25 0 0 -1" | head -3

echo
echo "== A plan that clears the pile (PDDL, certain support only)"
$pp plan --domain domains/pile.pddl --problem examples/problems/fig1_certain_edges.pddl 2>/dev/null
