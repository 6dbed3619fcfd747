#!/usr/bin/env bash
# Prints docs/planner.md's "On real recorded tracks" table: for each data set, its first N
# tracks (by name) as one session of `goalkeeper eval-prediction`, default settings, and the
# kalman RMS over the seed's at each horizon (below 1: the filter is better; "–": no sample
# reached that horizon).
# Usage: bash scripts/tracks/eval.sh BIN [DIR [N]]   (BIN: the goalkeeper binary, e.g.
# build/ci/bin/goalkeeper; DIR default ~/.cache/goalkeeper/tracks; N default 40)
set -euo pipefail
export LC_ALL=C
[[ $# -ge 1 ]] || { echo "usage: eval.sh BIN [DIR [N]]" >&2; exit 2; }
bin=$1
dir=${2:-${GK_TRACKS_DIR:-$HOME/.cache/goalkeeper/tracks}}
n=${3:-40}
conv=$dir/converted
[[ "$bin" == */* ]] || bin=$(command -v "$bin" || echo "$bin")
[[ -x "$bin" && -f "$bin" ]] || { echo "eval.sh: $bin is not an executable" >&2; exit 1; }
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")  # the tracks are read from their directory
[[ -d "$conv" ]] || { echo "eval.sh: no $conv: run fetch.sh and convert.sh first" >&2; exit 1; }

echo "| tracks | 50 ms | 100 ms | 200 ms | 300 ms | 500 ms |"
echo "|---|---|---|---|---|---|"
row() {  # row LABEL SUBDIR GLOB
  local label=$1 files
  mapfile -t files < <(cd "$conv/$2" 2>/dev/null && ls -1 -- $3 2>/dev/null | sort | head -n "$n")
  if ((${#files[@]} == 0)); then
    echo "eval.sh: no tracks in $conv/$2 matching $3" >&2
    return 1
  fi
  if ((${#files[@]} == 1 && n > 1)); then
    label="$label (1 track)"
  elif ((${#files[@]} < n)); then
    label="$label (${#files[@]} tracks)"
  fi
  local out
  out=$(cd "$conv/$2" && "$bin" eval-prediction --horizons 0.05 0.1 0.2 0.3 0.5 --track "${files[@]}")
  awk -v label="$label" '
    /^ *[0-9]+ ms / { r = $NF; if (r == "-") r = "–"; line = line " | " r; k++ }
    END { if (k != 5) exit 1; print "| " label line " |" }' <<<"$out" ||
    { echo "eval.sh: unexpected eval-prediction output for $2:" >&2; echo "$out" >&2; return 1; }
}
row "billiards, straight rolls" billiards_rolls '*.csv'
row "billiards, whole paths (cushions)" billiards_paths '*.csv'
row "air hockey, straight slides" airhockey_slides '*.csv'
row "air hockey, runs with hits" airhockey_runs '*.csv'
row "foosball" foosball '*.csv'
row "table tennis" tabletennis '*_p0.csv'  # the flight up to the first bounce
row "puck slide" puck_slide '*.csv'
