#!/usr/bin/env bash
# The main job, the whole story on the bundled model and data:
#   1. run the report's ten correlation tests, print the peaks;
#   2. compare with the bundled measurements (ISO/TS 18571, CORA): where the model fails;
#   3. diagnose: which physical effect is missing, add it and calibrate it with the base;
#   4. compare again with the diagnosed model; the table of error before and after;
#   5. the same on a lab's record (data/measurements/lab: two repeats of ball3 with a
#      pre-trigger, offsets, hum, drift, a spike, a 20 kHz channel, a defect channel):
#      data quality, repeats and the diagnosis.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
. scripts/build_env.sh
cmake --preset release -DTHORLX_SIMBODY="${THORLX_SIMBODY:-release}" -DTHORLX_BUILD_TESTS=OFF > /dev/null
cmake --build --preset release -j"$(nproc)"
out=${1:-out/demo}
S=data/scenarios
M=data/measurements
TESTS="ball1 ball2 ball3 heel1 heel2 achilles1 achilles2 achilles3 skin1 skin2"
scenarios=(); measurements=()
for t in $TESTS; do scenarios+=("$S/$t.json"); measurements+=("$M/$t"); done
bin=./build/release/apps

echo "== 1. the ten correlation tests on the bundled model"
$bin/thorlx-sim "${scenarios[@]}" --out "$out/runs" --quiet

echo
echo "== 2. compared with the bundled measurements ($M, see its README): where the model fails"
$bin/thorlx-compare --runs "$out/runs" --measurements $M --out "$out/compare-before" --quiet

echo
echo "== 3. diagnosis: which effect is missing (fits the base, screens the catalogue, refits, accepts)"
$bin/thorlx-diagnose --model models/thorlx_left.urdf --measurements "${measurements[@]}" --out "$out/diagnose"

echo
echo "== 4. compared again, with the diagnosed and calibrated model"
$bin/thorlx-compare --scenarios "${scenarios[@]}" --model "$out/diagnose/thorlx_left_diagnosed.urdf" \
  --measurements $M --out "$out/compare-after" --quiet > "$out/compare-after.txt"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
b = json.load(open(f"{out}/compare-before/comparison.json"))
a = json.load(open(f"{out}/compare-after/comparison.json"))
d = json.load(open(f"{out}/diagnose/diagnosis.json"))
tot = lambda j: {t["test"]: t["iso_total"] for t in j["tests"]}
tb, ta = tot(b), tot(a)
print("accepted effects:", ", ".join(d["accepted"]) or "none")
for s in d["steps"]:
    print(f"  {s['label']:<40} cost {s['cost']:.4g} = {s['floor_multiple']:.2f} x the noise floor")
print(f"what remains: {d['residual_kind']['kind']} ({d['residual_kind']['where']})")
print(f"{'test':<12}{'ISO before':>12}{'ISO after':>12}")
for t in tb:
    print(f"{t:<12}{tb[t]:>12.4f}{ta.get(t, float('nan')):>12.4f}")
print(f"{'all tests':<12}{b['iso_total']:>12.4f}{a['iso_total']:>12.4f}")
PY
echo
echo "== 5. a lab's record ($M/lab, see its README): data quality, two repeats, the diagnosis"
$bin/thorlx-compare --scenarios $S/ball3.json --measurements $M/lab --out "$out/compare-lab" --quiet | sed -n '2,4p;/mean of/,$p'
$bin/thorlx-diagnose --model models/thorlx_left.urdf --measurements $M/lab/ball3_1 $M/lab/ball3_2 \
  --out "$out/diagnose-lab" | sed -n '/^accepted:/,/^what remains/p'

echo
echo "reports (open offline): $out/compare-before/report.html  $out/compare-after/report.html  $out/compare-lab/report.html"
