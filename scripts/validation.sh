#!/usr/bin/env bash
# Regenerates every table of docs/validation.md: markers/BVH → poses, `kinspline validate`
# (K = 5) and the Python peers on the same held-out frames. Prints Markdown to stdout.
# Needs ../shared/data and the peers' packages:  pip install -r scripts/requirements.txt
# ONLY=name,name… limits the kinspline configurations (validate --only); PEERS=0 skips the peers.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p kinspline-cli
K=./target/release/kinspline
D=../shared/data
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
$K markers $D/kineticstoolkit/kinematics_racing_propulsion.c3d --rate 70 \
  --cluster ArmR1,ArmR2,ArmR3 --name ArmR --cluster ForearmR1,ForearmR2,ForearmR3 --name ForearmR \
  --cluster GloveR1,GloveR2,GloveR3 --name GloveR -o "$W/racing.csv" 2>/dev/null
for b in ArmR ForearmR GloveR; do
  { head -1 "$W/racing.csv"; grep "^$b," "$W/racing.csv"; } > "$W/racing_$b.csv"
done
$K markers $D/ezc3d-testfiles/Vicon.c3d --name box --complete-only \
  --cluster "boite:gauche_ext,boite:gauche_int,boite:droite_int,boite:droite_ext,boite:avant_gauche,boite:avant_droit,boite:arriere_droit,boite:arriere_gauche" \
  -o "$W/vicon_box.csv" 2>/dev/null
$K markers $D/kineticstoolkit/kinematics_basket_sprint.c3d --name ArmL --complete-only \
  --cluster "ArmL:Marker1,ArmL:Marker2,ArmL:Marker3,ArmL:Marker4" -o "$W/optitrack_arml.csv" 2>/dev/null
$K bvh $D/cmu-bvh11/131_01.bvh -o "$W/cmu_root.csv"
$K demo --output "$W/synthetic" > /dev/null
$K demo --jitter 0.3 --output "$W/jittered" > /dev/null
for f in racing_ArmR racing_ForearmR racing_GloveR vicon_box optitrack_arml cmu_root synthetic/gold jittered/gold; do
  echo "### $f"
  echo
  $K validate "$W/$f.csv" --decimate 5 --markdown ${ONLY:+--only "$ONLY"} | grep -v '^body\|^[0-9]' | sed '/^$/d'
  if [ "${PEERS:-1}" != 0 ]; then python3 scripts/peers.py "$W/$f.csv" --decimate 5 --markdown; fi
  echo
done
