#!/usr/bin/env bash
# make bench: speed figures of this machine, each measured side by side with its baseline in
# one run (medians). BENCH_RTF1=0 skips the real-time (rtf 1) closed-loop run (7-8 minutes).
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
bin=devel/lib
echo "# make bench — $(date -u +%Y-%m-%d) on $(nproc) cores, $(uname -m)"
section() { echo; echo "## $*"; }
run() { if [ -x "$1" ]; then "$@"; else echo "(missing: $1 — build first)"; fi; }

section "Simulator core (dynamics + thrusters + current + sensors)"
run $bin/hrov_sim/sim_bench

section "Closed loop: manual_mode_switch (simulator + vehicle side + scripted operator, lockstep)"
/usr/bin/python3 scripts/bench_closed_loop.py manual_mode_switch --repeat 3 ${BENCH_RTF1:+--rtf1 $BENCH_RTF1}

section "Every scenario at rtf 0 (real-time factor, start-up included); BENCH_SCENARIOS=0 skips"
[ "${BENCH_SCENARIOS:-1}" != 0 ] && /usr/bin/python3 scripts/bench_scenarios.py

section "Tether cable alone (ANCF, 6 elements, dt 1 ms)"
run $bin/hrov_tether/tether_bench --repetitions 5

section "Sonar simulator (under_ice, 512 beams, 60 m)"
run $bin/hrov_sim/sonar_bench

section "Camera simulator: reference (before issue 18), previous (first speed-up) and current renderer (1 and 2 threads), same poses, interleaved"
run $bin/hrov_sim/camera_bench --repeat 5

section "OctoMap per ping (insert + occupied voxels) vs the previous full-tree update and walk"
run $bin/hrov_sonar/map_bench

section "Obstacle detection vs the scikit-image reference"
[ -f src/hrov_sonar/scripts/bench_detection.py ] && /usr/bin/python3 src/hrov_sonar/scripts/bench_detection.py --repeat 15

section "Detection on real annotated FLS frames (marine-debris ARIS set; HROV_FLS_DATASET=DIR, skipped without it)"
[ -f src/hrov_sonar/scripts/eval_fls_dataset.py ] && /usr/bin/python3 src/hrov_sonar/scripts/eval_fls_dataset.py

section "Field codec and burst frames (10^6-frame seeded mutation fuzz)"
run $bin/hrov_comms/codec_bench --frames 1000000

section "Image codecs (VQ sonar, DEBT camera) against the thesis's figures"
run $bin/hrov_comms/image_codec_bench

section "DEBT vs OpenJPEG at equal bytes"
[ -f src/hrov_comms/scripts/compare_debt_openjpeg.py ] && /usr/bin/python3 src/hrov_comms/scripts/compare_debt_openjpeg.py

section "Tether vs MoorDyn (PyPI moordyn, installed on demand): static tension and speed at 1 ms"
[ -f src/hrov_tether/scripts/moordyn_compare.py ] && /usr/bin/python3 src/hrov_tether/scripts/moordyn_compare.py --reps 5 --bench-seconds 20 --bench-elements 6

section "Campaign throughput (avoid_waypoint worlds, --jobs 1 and --jobs 2); BENCH_CAMPAIGN=0 skips"
[ "${BENCH_CAMPAIGN:-1}" != 0 ] && /usr/bin/python3 scripts/bench_campaign.py --worlds 4

section "Report of one under_ice run: the analysis of 79d4d9a vs this tree (median of 3, metrics compared); BENCH_REPORT=0 skips, BENCH_REPORT_RUN=DIR reuses a run (else under_ice is simulated once)"
[ "${BENCH_REPORT:-1}" != 0 ] && /usr/bin/python3 scripts/bench_report.py ${BENCH_REPORT_RUN:-} --repeat "${BENCH_REPORT_REPEAT:-3}"
