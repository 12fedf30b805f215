#!/usr/bin/env bash
# Installs every Debian bookworm package that pumatune's build, tests and main job need.
#   bash deploy/deps.sh            everything
#   bash deploy/deps.sh --build    only what building and running the binaries needs (the main
#                                  job, and the image's build stage)
# Idempotent: prints nothing and installs nothing when all is present.
set -euo pipefail

# CMake's configure finds all of these (GoogleTest too: tests/ is part of the build).
packages=(
  build-essential cmake pkg-config
  libeigen3-dev
  libgrpc++-dev libgrpc-dev protobuf-compiler protobuf-compiler-grpc libprotobuf-dev
  libabsl-dev libsqlite3-dev
  libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev
  prometheus-cpp-dev  # --metrics-listen (worker/metrics/)
  libcivetweb-dev libjs-chart.js  # --http-listen: the dashboard's server and its charts
)
if [ "${1:-}" != --build ]; then
  packages+=(
    sqlite3 openssl  # the tests read the store and make TLS keys with them
    python3  # tests/deploy picks free ports with it
    gnuplot-nox  # pumatune report draws its figures with it
    chromium     # tests/client/report/report_test.cc opens the report's index.html headless
    libpagmo-dev  # bench_search only: the peer it is compared with
    clang-format  # the CTest test clang_format (tests/lint.sh --format-only)
    prometheus  # promtool: tests/integration/metrics_test.cc checks the metrics with it
  )
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
