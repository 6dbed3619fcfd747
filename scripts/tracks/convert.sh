#!/usr/bin/env bash
# Converts the raw files fetch.sh downloaded (DIR/raw/) into eval-prediction CSVs (t,x,y[,z],
# s and m) in DIR/converted/<set>/, one directory per data set of docs/planner.md's table.
# Usage: bash scripts/tracks/convert.sh [DIR]     (default ~/.cache/goalkeeper/tracks)
# Needs python3 (standard library only). Existing DIR/converted/ is replaced.
set -euo pipefail
export LC_ALL=C  # the file order below, and so the output names, must not depend on the locale
here=$(cd "$(dirname "$0")" && pwd)
dir=${1:-${GK_TRACKS_DIR:-$HOME/.cache/goalkeeper/tracks}}
raw=$dir/raw
out=$dir/converted
py=${PYTHON:-python3}
command -v "$py" >/dev/null || { echo "convert.sh: needs python3" >&2; exit 1; }

missing=0
while read -r dest _; do
  [[ -z "$dest" || "$dest" == \#* ]] && continue
  [[ -f "$raw/$dest" ]] || { echo "convert.sh: missing $raw/$dest" >&2; missing=1; }
done <"$here/sources.txt"
((missing == 0)) || { echo "convert.sh: run fetch.sh $dir first" >&2; exit 1; }

rm -rf "$out"
mkdir -p "$out"
pkl=$raw/billiards/20221225_2_Match_Ersin_Cemal.pkl
"$py" "$here/carom_pkl_to_tracks.py" "$pkl" --mode segments --out "$out/billiards_rolls"
"$py" "$here/carom_pkl_to_tracks.py" "$pkl" --mode ball --out "$out/billiards_paths"
# The order of the inputs sets the piece numbers in the names (so which tracks come first).
puck=()
for f in position-mar-12-1 position-mar-12-2 position-mar-12-3 position-mar-14-1 position-mar-14-2 \
         puck_data_2_old puck_data_noise puck_data_noise_beam puck_movement_data puck_movement_data2; do
  puck+=("$raw/airhockey/$f.csv")
done
"$py" "$here/ubc_airhockey_to_tracks.py" "${puck[@]}" --mode segments --out "$out/airhockey_slides"
"$py" "$here/ubc_airhockey_to_tracks.py" "${puck[@]}" --mode runs --out "$out/airhockey_runs"
"$py" "$here/kickercam_to_tracks.py" "$raw"/foosball/v2.h265.csv "$raw"/foosball/v3.h265.csv "$raw"/foosball/v4.h265.csv \
  --out "$out/foosball"
"$py" "$here/spindoe_to_tracks.py" "$raw/tabletennis/trajectories.zip" --out "$out/tabletennis"
"$py" "$here/epfl_airhockey_to_tracks.py" "$raw/puck_slide/hit_5-IIWA_7.csv" --out "$out/puck_slide/hit_5-IIWA_7.csv"
echo "converted into $out. Next: bash $here/eval.sh BIN $dir"
