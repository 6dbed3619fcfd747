#!/usr/bin/env bash
# Installs goalkeeper's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are left alone, so it is safe to run before every build.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libbox2d-dev
  # nlohmann's JSON: the syntax check every --json file passes before it is written.
  nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  liblz4-dev libopencv-dev libpcl-dev
  # LCM (the processes' transport, lcm-gen for the message types, lcm-logger/-logplayer/-spy);
  # Debian's lcm.pc requires glib's development files, which liblcm-dev does not pull in.
  liblcm-dev liblcm-bin libglib2.0-dev
  # The `fuzz` preset: clang++ with -fsanitize=fuzzer, whose libFuzzer runtime
  # (libclang_rt.fuzzer) Debian 12 ships in libclang-rt-14-dev, not in clang itself.
  clang libclang-rt-14-dev
)
# lcm-spy's Java classes for our message types are built when a JDK is installed; the JDK
# itself is not pulled in (it is large), only LCM's jar next to it.
if command -v javac >/dev/null 2>&1; then
  packages+=(liblcm-java)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
