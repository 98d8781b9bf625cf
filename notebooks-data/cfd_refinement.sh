#!/bin/bash
# CD refinement study (issue 6, targets.md): NACA 0012, M = 0.5, alpha = 1.25 deg, inviscid. The exact
# CD is 0, so the numerical drag must fall at about second order. Quasi-2D slabs, each level 2x finer
# than the one before in every layer direction: points_around and o_grid_cells doubled, first_height
# halved, growth square-rooted (the O-grid keeps its extent), the far-field triangle size far_size
# halved (2 pi R / 48 at level 1, Gmsh's default); the far field stays at R = 25 chords, so the node
# count grows 4x per level. Level 1 is the CI slab of cfd-naca0012-m05.toml.
#   notebooks-data/cfd_refinement.sh [BUILD_DIR] [LEVELS] [OUT_DIR]   (default build/, "0 1 2", runs/cfd-refinement)
#   notebooks-data/cfd_refinement.sh build "0 1 2 3"                  (level 3: ~200k nodes, much longer)
# Writes OUT_DIR/L<k>/ (the runs) and notebooks-data/cfd_refinement.csv:
#   level,nodes,h,CL,CD,iterations,residual_drop,seconds   (h = 1 / sqrt(nodes per layer); seconds: the solve)
# Residual drop 1e-7 (level 0 stalls at 4e-8; CD is then settled to 1e-4 of itself), and prints the observed order p = log2(CD_k-1 / CD_k) between consecutive levels.
set -u
cd "$(dirname "$0")/.."
B=${1:-build}/tools/aerobif
LEVELS=${2:-"0 1 2"}
O=${3:-runs/cfd-refinement}
CSV=notebooks-data/cfd_refinement.csv
mkdir -p $O
echo "level,nodes,h,CL,CD,iterations,residual_drop,seconds" > $CSV
for k in $LEVELS; do
  r=$((1 << k))                                      # 1, 2, 4, 8
  n=$((96 * r)); m=$((12 * r))
  h=$(awk -v r=$r 'BEGIN { printf "%.6g", 4e-3 / r }')
  g=$(awk -v r=$r 'BEGIN { printf "%.6f", exp(log(1.3225) / r) }')   # 1.15^2 at level 0, 1.15 at level 1
  f=$(awk -v r=$r 'BEGIN { printf "%.6g", 2 * 3.14159265358979 * 25 / (24 * r) }')  # far-field triangle size [chords]
  echo "== level $k: $n points around, $m O-grid cells, first height $h, growth $g, far-field size $f"
  $B cfd models/cases/cfd-naca0012-m05.toml --out $O/L$k --quiet \
    --set cfd.mesh.points_around=$n --set cfd.mesh.o_grid_cells=$m \
    --set cfd.mesh.first_height=$h --set cfd.mesh.growth=$g --set cfd.mesh.far_size=$f \
    --set cfd.solver.max_iterations=40000 --set cfd.solver.residual_drop=1e-7
  echo "   exit $?"
  /usr/bin/python3 - "$O/L$k/forces.json" "$k" >> $CSV <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
nodes = j["mesh"]["nodes"]
h = (nodes / 2) ** -0.5          # 2 layers: h ~ 1 / sqrt(nodes per layer)
print(f'{sys.argv[2]},{nodes},{h:.6g},{j["CL"]:.6f},{j["CD"]:.6e},{j["iterations"]},{j["residual_drop"]:.3e},{j["seconds"]:.1f}')
PY
done
cat $CSV
/usr/bin/python3 - $CSV <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for a, b in zip(rows, rows[1:]):
    p = math.log(float(a["CD"]) / float(b["CD"])) / math.log(float(a["h"]) / float(b["h"]))
    q = math.log2(float(a["CD"]) / float(b["CD"]))
    print(f'levels {a["level"]} -> {b["level"]}: observed order {p:.2f} (on h from the node count), {q:.2f} (on the refinement ratio 2)')
PY
