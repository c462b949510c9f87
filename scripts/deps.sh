# Sourced by demo.sh and test.sh: installs the Debian 12 packages pileplan needs, if missing,
# and configures and builds. Each phase prints one line; apt's, dpkg's, CMake's and the
# compiler's own output goes to a log under build/ (named in the line), and a failing phase
# prints the tail of its log. PILEPLAN_VERBOSE=1 shows everything instead.
PILEPLAN_APT_PACKAGES=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev libfcl-dev libcgal-dev libgmp-dev libmpfr-dev libboost-graph-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev liburdfdom-dev liborocos-kdl-dev libpcl-dev libpng-dev libbullet-dev libcairo2-dev coinor-libclp-dev
  graphviz clang libclang-rt-14-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  chromium  # headless, for the viewer's browser tests (pileplan view); they skip without it
)

# pileplan_run_logged LOG DESCRIPTION COMMAND...: one line, the command's output in LOG.
pileplan_run_logged() {
  local log="$1" what="$2"; shift 2
  mkdir -p "$(dirname "$log")"
  if [ "${PILEPLAN_VERBOSE:-0}" = 1 ]; then
    echo "pileplan: $what" >&2
    "$@"
    return
  fi
  echo "pileplan: $what (log: $log)" >&2
  local start=$SECONDS
  if ! "$@" >"$log" 2>&1; then
    echo "pileplan: failed: $what; the end of $log:" >&2
    tail -n 40 "$log" >&2
    return 1
  fi
  local warnings
  warnings=$(grep -c 'warning:' "$log" || true)
  if [ "$warnings" -gt 0 ]; then
    echo "pileplan:   done in $((SECONDS - start)) s, $warnings compiler warning(s): see $log" >&2
  fi
}

pileplan_ensure_deps() {
  local missing=() p
  for p in "${PILEPLAN_APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  local log="$PWD/build/logs/apt"
  # A fresh machine has no package lists until apt-get update has run once.
  pileplan_run_logged "$log-update.log" "updating the package lists" $sudo apt-get update
  pileplan_run_logged "$log-install.log" "installing ${#missing[@]} packages: ${missing[*]}" \
    env DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends \
    "${missing[@]}"
}

# pileplan_configure_and_build DIR TARGET [CMAKE ARGS...]: TARGET "all" builds everything.
pileplan_configure_and_build() {
  local dir="$1" target="$2"; shift 2
  # Paths relative to the checkout in ccache's keys: another clone of the same code hits.
  export CCACHE_BASEDIR="$PWD"
  local logs="$PWD/build/logs"
  local name
  name=$(basename "$dir")
  pileplan_run_logged "$logs/configure-$name.log" "configuring $dir" \
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@"
  pileplan_run_logged "$logs/build-$name.log" "building $dir (target $target)" \
    cmake --build "$dir" -j2 --target "$target"
}
