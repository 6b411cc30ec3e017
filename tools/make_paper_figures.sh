#!/usr/bin/env bash
# Regenerate the figures of docs/reproduce-paper.md with the project's own commands (case study, defaults).
# Run from the repository root after `make test` (or any make target) has set up .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
hooksim=.venv/bin/hooksim
out=docs/figures
mkdir -p "$out"
"$hooksim" eigen --json > "$out/eigen.json"
"$hooksim" rao --plot "$out/fig5_roll_rao.png" --json > "$out/fig5_roll_rao.json"
"$hooksim" rao --tugger-damping 0.05 --plot "$out/fig5_roll_rao_tugger5.png" --json > "$out/fig5_roll_rao_tugger5.json"
"$hooksim" capability --tp 7,9.5,12 --headings-deg 0:360:10 --seeds 5 --duration 10000 \
    --criterion relative:0.2 --criterion absolute:0.2 --json --out "$out/capability_table.json" \
    --plot "$out/fig6_7_capability.png" > "$out/capability.json"
# the same workload with the calm-water GZ curve: the lever comparison in docs/reproduce-paper.md
"$hooksim" capability --tp 7,9.5,12 --headings-deg 0:360:10 --seeds 5 --duration 10000 \
    --criterion relative:0.2 --criterion absolute:0.2 --lever calm --json > "$out/capability_calm.json"
.venv/bin/python tools/lever_comparison.py "$out/capability.json" "$out/capability_calm.json" --write
"$hooksim" daf --tp 7,9.5,12 --heading-deg 90 --hs 0.5:3.0:0.5 --seeds 5 --duration 10000 --json \
    --plot "$out/fig8_daf.png" > "$out/daf.json"
"$hooksim" simulate --hs 2 --tp 9.5 --heading-deg 90 --seeds 1 --duration 600 --plot "$out/simulate_hs2_tp9.5_beam.png" \
    --json > "$out/simulate.json"
echo "figures written to $out"
