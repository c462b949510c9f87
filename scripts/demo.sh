#!/usr/bin/env bash
# Installs what is missing, builds pileplan (Release) and runs it on the paper's Fig. 1 scene:
# a box of coffee filters lying across a container that it may hold up from above, ARMAR-III
# in front of the table. Then it clears a pile of thirteen objects.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
pileplan_ensure_deps
pileplan_configure_and_build build pileplan

pp=./build/src/pileplan
scene=examples/scenes/fig1_coffee_filters.json
robot=examples/robots/armar3_upper_body.urdf
out=build/demo
mkdir -p "$out"

echo "== Support graph of $scene (α10N + UD; uncertain: may hold up from above)"
$pp support "$scene"
$pp support "$scene" --format dot -o "$out/fig1_support.dot"
if $pp support "$scene" --format svg -o "$out/fig1_support.svg"; then
  echo "(graph picture: $out/fig1_support.svg)"
fi

echo
echo "== Plan to lift the filters: a safe bimanual step, checked by bimanual IK"
$pp plan --domain domains/pile.pddl --scene "$scene" --robot "$robot" \
  --goal "(holding right filters)" 2>/dev/null
$pp plan --domain domains/pile.pddl --scene "$scene" --robot "$robot" \
  --goal "(holding right filters)" --format json --plan-file "$out/fig1_plan.json" 2>/dev/null
echo "(plan with poses and IK solution: $out/fig1_plan.json)"

echo
echo "== Monitoring: nothing fell into the left hand, so the uncertain edge goes (G_corr),"
echo "   and planning again from the corrected graph needs one hand only"
$pp support "$scene" --format json -o "$out/fig1_graph.json"
$pp correct "$out/fig1_graph.json" --target filters --secured container --hand left --no-fall \
  --emit corrected -o "$out/fig1_corrected.json"
$pp plan --domain domains/pile.pddl --scene "$scene" --robot "$robot" \
  --graph "$out/fig1_corrected.json" --goal "(holding right filters)" 2>/dev/null

echo
echo "== Pictures of Fig. 1: the scene with its support edges, the clearing plan's storyboard,"
echo "   an interactive 3D view (one HTML file, works offline)"
$pp draw "$scene" -o "$out/fig1.png"
$pp plan --domain domains/pile.pddl --scene "$scene" --robot "$robot" --clear --format json \
  --plan-file "$out/fig1_clear.json" --storyboard "$out/fig1_storyboard" 2>/dev/null
$pp view "$scene" --plan "$out/fig1_clear.json" -o "$out/fig1_view.html" >/dev/null
echo "(picture: $out/fig1.png; storyboard: $out/fig1_storyboard/index.html;"
echo " viewer: $out/fig1_view.html, a step slider through the plan; #step=K in the address opens step K)"

echo
echo "== Clearing examples/scenes/pile_of_ten.json (13 objects)"
$pp plan --domain domains/pile.pddl --scene examples/scenes/pile_of_ten.json --robot "$robot" --clear

echo
echo "== Support relations of every example scene against ground truth (paper Table I)"
$pp eval --table examples/scenes
