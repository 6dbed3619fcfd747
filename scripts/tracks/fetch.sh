#!/usr/bin/env bash
# Downloads the public recorded tracks behind docs/planner.md's "On real recorded tracks"
# table from their original GitHub repositories, each file at a fixed commit (sources.txt),
# into DIR/raw/ (default ~/.cache/goalkeeper/tracks). Nothing is written into the repository.
# Usage: bash scripts/tracks/fetch.sh [DIR]
# Needs curl and https access to raw.githubusercontent.com (GK_TRACKS_RAW_BASE overrides the
# address, e.g. a mirror laid out as BASE/OWNER/REPO/COMMIT/PATH). Files already present with
# the right checksum are kept. About 8 MB.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=${1:-${GK_TRACKS_DIR:-$HOME/.cache/goalkeeper/tracks}}
base=${GK_TRACKS_RAW_BASE:-https://raw.githubusercontent.com}
repo_root=$(cd "$here/../.." && pwd)

command -v curl >/dev/null || { echo "fetch.sh: needs curl" >&2; exit 1; }
# Refuse a directory inside the repository before creating anything.
abs=$dir
[[ "$abs" == /* ]] || abs=$PWD/$abs
parent=$abs
while [[ ! -d "$parent" ]]; do parent=$(dirname "$parent"); done
parent=$(cd "$parent" && pwd -P)
case "$parent/" in
  "$(cd "$repo_root" && pwd -P)"/*) echo "fetch.sh: $dir is inside the repository; the data are not to be committed: name a directory outside it" >&2; exit 1 ;;
esac
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

sha256() {
  if command -v sha256sum >/dev/null; then sha256sum "$1" | cut -d' ' -f1; else shasum -a 256 "$1" | cut -d' ' -f1; fi
}

n=0
while read -r dest repo commit path sum; do
  [[ -z "$dest" || "$dest" == \#* ]] && continue
  out="$dir/raw/$dest"
  if [[ -f "$out" && "$sum" != - && "$(sha256 "$out")" == "$sum" ]]; then
    n=$((n + 1))
    continue
  fi
  url="$base/$repo/$commit/$path"
  mkdir -p "$(dirname "$out")"
  status=0
  err=$(curl -sS --fail --location --retry 2 --connect-timeout 20 -o "$out.part" "$url" 2>&1) || status=$?
  if ((status != 0)); then
    rm -f "$out.part"
    err=${err##*$'\n'}  # curl --retry repeats the message
    case $status in
      5 | 6 | 7 | 28 | 35 | 60)
        echo "fetch.sh: cannot reach ${base#*://} (offline, or a proxy/firewall blocks it?): $err" >&2 ;;
      22) echo "fetch.sh: $url is not there (moved or removed upstream?): $err" >&2 ;;
      *) echo "fetch.sh: downloading $url failed: $err" >&2 ;;
    esac
    echo "fetch.sh: nothing more fetched; files already in $dir/raw are kept. Run again when online." >&2
    exit 1
  fi
  if [[ "$sum" != - && "$(sha256 "$out.part")" != "$sum" ]]; then
    rm -f "$out.part"
    echo "fetch.sh: $url has not the content it had when the table was made (sha256 differs)" >&2
    exit 1
  fi
  mv "$out.part" "$out"
  echo "fetched $repo@${commit:0:8} $path -> raw/$dest"
  n=$((n + 1))
done <"$here/sources.txt"
echo "$n raw files in $dir/raw. Next: bash $here/convert.sh $dir"
