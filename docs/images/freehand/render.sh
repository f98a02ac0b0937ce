#!/bin/sh
# Fits the samples of make_samples.py into two scenes and renders the freehand pictures of the
# README and docs/FORMAT.md. Run from the repository root after `cargo build --release`.
set -e
xbsc=target/release/xbsc
dir=docs/images/freehand
colors="#d84315,#1565c0"

cp $dir/canvas-readme.json $dir/freehand.json
for name in pressure nib sweep; do
  $xbsc fit $dir/$name.samples.json --scene $dir/freehand.json -o $dir/freehand.json \
    --id $name --width 2:22 --color "$colors" --stats
done
$xbsc fit $dir/mouse.samples.json --scene $dir/freehand.json -o $dir/freehand.json \
  --id mouse --width 2:22 --pressure speed --color "$colors" --stats
$xbsc render $dir/freehand.json -o docs/images/freehand.png --mode flat
$xbsc render $dir/freehand.json -o docs/images/freehand-outline.png --mode outline

cp $dir/canvas-tilt.json $dir/tilt.json
for k in 0 1 2 3; do
  $xbsc fit $dir/tilt-$k.samples.json --scene $dir/tilt.json -o $dir/tilt.json \
    --id tilt-$k --width 2:50 --color "$colors"
done
$xbsc render $dir/tilt.json -o docs/images/freehand-tilt.png --mode flat
