# Sourced by demo.sh and test.sh: installs the Debian 12 packages pileplan needs, if missing.
PILEPLAN_APT_PACKAGES=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev libfcl-dev libcgal-dev libgmp-dev libmpfr-dev libboost-graph-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev liburdfdom-dev liborocos-kdl-dev libpcl-dev libpng-dev
  graphviz clang libclang-rt-14-dev
)

pileplan_ensure_deps() {
  local missing=() p
  for p in "${PILEPLAN_APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "pileplan: installing missing packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  # A fresh machine has no package lists until apt-get update has run once.
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# pileplan_configure_and_build DIR TARGET [CMAKE ARGS...]: TARGET "all" builds everything.
pileplan_configure_and_build() {
  local dir="$1" target="$2"; shift 2
  # Paths relative to the checkout in ccache's keys: another clone of the same code hits.
  export CCACHE_BASEDIR="$PWD"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build "$dir" -j2 --target "$target"
}
