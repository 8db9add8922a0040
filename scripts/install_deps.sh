#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs, only those missing.
# Idempotent; uses sudo when not root.
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libgrpc++-dev protobuf-compiler-grpc protobuf-compiler libprotobuf-dev grpc-proto
  libabsl-dev libeigen3-dev liburdfdom-dev libfcl-dev libccd-dev liboctomap-dev
  prometheus-cpp-dev libyaml-cpp-dev libassimp-dev nlohmann-json3-dev libcli11-dev
  libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev libompl-dev
  python3 python3-h5py python3-numpy python3-grpcio python3-pykdl clang-format ccache
  openssl  # tests/service/tls_auth_test makes its certificates at test time
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
