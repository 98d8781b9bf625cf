#!/bin/bash
# Re-runs the verification of the Fig. 7b and Fig. 10 LCO diagrams by direct simulation (issue 4) and
# collects the results into notebooks-data/verify_lco.csv (notebooks-data/verify_lco.md discusses them).
#   notebooks-data/verify_lco_campaign.sh [BUILD_DIR]     (default build/; about 2 h CPU)
# 1. The diagrams, with UZ labels at speeds where the branches are checked (continuation.at).
# 2. Every labelled point of every periodic branch, started on its stored orbit (unstable orbits: just
#    inside and just outside), then points between labels from the perturbed equilibrium.
set -u
cd "$(dirname "$0")/.."
B=${1:-build}/tools/aerobif
O=runs-verify
mkdir -p $O
LOG=$O/campaign.log
: > $LOG
d() { echo "== diagram $*" | tee -a $LOG; $B diagram "$@" --quiet --no-plot >> $LOG 2>&1; }
v() { echo "== verify $*" >> $LOG; $B verify "$@" --quiet --no-plot >> $LOG 2>&1; echo "rc=$?" >> $LOG; }

d models/cases/hgw-fig7b.toml --out $O/hgw-fig7b-uz \
  --set "continuation.at=[15.9525, 15.953, 16.0, 16.3, 16.51, 16.52, 16.53, 16.545, 17.0, 19.0, 21.6, 22.0, 22.19, 22.21, 22.23]"
d models/cases/hgw-fig10-ar33.toml --out $O/hgw-fig10-ar33-uz --set "continuation.at=[20.0, 22.0, 25.0, 26.5, 28.0, 29.5]"
d models/cases/hgw-fig10-ar40.toml --out $O/hgw-fig10-ar40-uz \
  --set "continuation.at=[17.5, 19.0, 21.0, 22.0, 23.0, 25.0, 26.5, 27.0, 27.8, 28.8]"

# Labelled points of the periodic branches (branch ids > the equilibrium branch's are periodic here).
for R in $O/hgw-fig7b-uz $O/hgw-fig10-ar33-uz $O/hgw-fig10-ar40-uz; do
  kinds=$(/usr/bin/python3 -c "import json,sys; d=json.load(open('$R/diagram.json')); print(' '.join(str(b['id']) for b in d['branches'] if b.get('kind')=='periodic'))")
  for L in $(awk -F, -v k=" $kinds " 'NR>1 && index(k, " "$3" ") && $1!~/^(HB|BP)/ {print $1}' $R/special_points.csv); do
    v $R/$L
  done
done
# Points between labels, from the perturbed equilibrium (they check the interpolated branch).
for P in 20 22 25 26.5 28 29.5; do v $O/hgw-fig10-ar33-uz --branch 2 --p $P --max-periods 5000; done
for P in 17.5 19 21 23 25 26.5 27 27.8 28.0 28.8; do v $O/hgw-fig10-ar40-uz --branch 2 --p $P --max-periods 5000; done
for P in 15.9527 16.3 19.0; do v $O/hgw-fig7b-uz --branch 2 --p $P; done
v $O/hgw-fig7b-uz --branch 2 --p 17.0 --max-periods 2000
v $O/hgw-fig7b-uz --branch 3 --p 22.0
# Next to the Hopf points of Fig. 7b the growth is slow (Re lambda ~ 5e-4 /s): a larger start, long runs.
v $O/hgw-fig7b-uz --branch 2 --p 16.53 --perturb 1e-2 --max-periods 16000
v $O/hgw-fig7b-uz --branch 3 --p 22.23 --perturb 1e-2 --max-periods 16000
v $O/hgw-fig7b-uz --branch 2 --p 16.545 --perturb 1e-2 --max-periods 8000

${AEROBIF_PYTHON:-/usr/bin/python3} notebooks-data/verify_lco.py $O/hgw-fig7b-uz $O/hgw-fig10-ar33-uz $O/hgw-fig10-ar40-uz
