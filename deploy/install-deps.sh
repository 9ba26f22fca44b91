#!/usr/bin/env bash
# Installs every Debian 12 package that phri's build, tests and tools need.
# Idempotent: packages already present are left alone. Run as root (or with sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache git
  # middleware: LCM (library, lcm-gen / lcm-logger / lcm-logplayer, Java for lcm-spy); lcm.pc needs glib
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev
  # a JDK to build the Java jar of phri's types, and jchart2d, which lcm-spy's plots need (tools/phri-spy)
  default-jdk-headless libjchart2d-java
  # math, optimisation, collision, robot description, physics
  libeigen3-dev coinor-libipopt-dev libfcl-dev liburdfdom-dev libbullet-dev
  # allocator (tcmalloc): Ipopt's many small allocations per QP
  libgoogle-perftools-dev
  # config, interchange, command lines, logging
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  # HMAC-SHA256 authentication of arm commands (OpenSSL's libcrypto)
  libssl-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (tests/fuzz): clang with libFuzzer and the ASan/UBSan runtimes (not a recommend of clang)
  clang libclang-rt-14-dev
  # network namespaces for multi-process tests
  iproute2
  # phri-viz: Boost.Beast (header-only, HTTP + WebSocket on Asio) for its server; node and npm to
  # build its page (three.js, urdf-loader); chromium for the page test (headless); socat to
  # forward the page's port into the demo's namespace (run-system.sh --viz)
  libboost-dev nodejs chromium socat
  # plots and statistics in reports (Debian's python, not a virtualenv)
  python3 python3-numpy python3-scipy python3-matplotlib
  # the `phri` Python module (python/): pybind11 and the interpreter's headers
  pybind11-dev python3-dev
)
# Debian's nodejs needs its npm package; a nodejs from elsewhere (NodeSource) brings npm itself
# and conflicts with Debian's.
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
