#!/usr/bin/env bash
# Regenerates data/measurements/lab/ (README.md here, "A lab's record"): a raw thorlx-synth
# run of ball3 at 20 kHz with the bundled sets' hidden effect, no noise and no filter, then
# make_lab_example.py makes of it two repeats as a lab delivers them. Needs a built tree.
set -euo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -e 's/"output_rate_hz": 10000/"output_rate_hz": 20000/' -e "s|\.\./\.\./models/|$PWD/models/|" data/scenarios/ball3.json > "$tmp/ball3.json"
grep -q '"output_rate_hz": 20000' "$tmp/ball3.json"
./build/release/apps/thorlx-synth "$tmp/ball3.json" --model models/thorlx_left.urdf --out "$tmp/raw" \
  --set achilles_cable.hysteresis_force=150 --noise 0 --cfc 0
rm -rf data/measurements/lab
python3 data/measurements/make_lab_example.py "$tmp/raw/ball3" data/measurements/lab
