#!/usr/bin/env bash
# Seeds the fuzz corpora (fuzz/corpus/<target>/, not committed) from the shared recordings and
# from files the project generates itself.
set -euo pipefail
cd "$(dirname "$0")/.."
D=../shared/data
C=fuzz/corpus
mkdir -p $C/pose_table $C/c3d $C/trc $C/bvh $C/spline
cargo build --release -q -p kinspline-cli
K=./target/release/kinspline
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
$K demo --output "$W/demo" >/dev/null
head -40 "$W/demo/keys.csv" > $C/pose_table/keys.csv
head -20 "$W/demo/gold.csv" > $C/pose_table/gold.csv
$K interpolate "$W/demo/keys.csv" --per-segment 1 --rotation-form matrix | head -10 > $C/pose_table/matrix.csv
$K interpolate "$W/demo/keys.csv" --per-segment 1 --rotation-form homogeneous | head -10 > $C/pose_table/homogeneous.csv
if [ -d $D ]; then
  cp $D/ezc3d-testfiles/Vicon.c3d $D/kineticstoolkit/*.c3d $C/c3d/
  head -c 40000 $D/cmu-bvh11/131_01.bvh > $C/bvh/cmu_head.bvh
  $K markers $D/ezc3d-testfiles/Vicon.c3d --cluster "boite:gauche_ext,boite:gauche_int,boite:droite_int" 2>/dev/null | head -30 > $C/pose_table/box.csv
fi
printf 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 2\nFrame Time: .01\n0 0 0 0 0 0\n1 0 0 10 20 30\n' > $C/bvh/small.bvh
printf 'PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t2\t3\tmm\t100\t1\t2\nFrame#\tTime\tA\t\t\tB\t\t\tC\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n\n1\t0\t0\t0\t0\t1\t0\t0\t0\t1\t0\n2\t0.01\t0\t0\t0\t1\t0\t0\t0\t1\t1\n' > $C/trc/small.trc
python3 - <<'PY'
import struct
keys = [(0.0, 1, 0, 0, 0, 0, 0, 0, 0), (0.5, 0.9, 0.1, 0.2, 0.1, 1, 2, 3, 0), (1.2, 0.7, 0.3, 0.4, 0.2, 3, 1, 0, 0), (2.0, 0.5, 0.5, 0.5, 0.5, 5, 0, 1, 0)]
q = [0.1, 0.7, 1.9]
for sel in (0, 2, 4, 10, 18, 34):
    with open(f"fuzz/corpus/spline/seed{sel}", "wb") as f:
        f.write(bytes([sel]) + b"".join(struct.pack("<9d", *k) for k in keys) + struct.pack(f"<{len(q)}d", *q))
PY
echo "corpora in $C"
