#!/usr/bin/env bash
# Runs a fixed list of CLI commands (every subcommand, --json and text output, bad inputs) on the
# shared data and writes each one's exit status, stdout and stderr to OUTDIR/log: run it for two
# builds and diff the logs to show that a refactoring changed no output.
#   scripts/compare-cli-outputs.sh BUILD_A/shapeprint /tmp/a; ... BUILD_B/shapeprint /tmp/b;
#   diff /tmp/a/log /tmp/b/log   (progress-bar timings differ from run to run)
set -u
S=$(realpath "$1"); O=$2; D=$(realpath "${SHAPEPRINT_DATA:-$(dirname "$0")/../../shared/data}")
rm -rf "$O"; mkdir -p "$O"; cd "$O"
R=$D/bunny/reconstruction; SC=$D/bunny/scans; H=$D/articulated/sumner_horse; T=$D/articulated/tosca
n=0
run() { n=$((n+1)); { echo "## $*"; "$S" "$@" >out.$n 2>err.$n; echo "status $?"; } >> log; sed -e "s|$O|OUT|g" out.$n err.$n >> log; rm -f out.$n err.$n; }
run fingerprint $R/bun_zipper_res3.ply $R/bun_zipper_res4.ply $R/bun_zipper_res2.ply -o fp --json
run fingerprint $T/wolf0.off $T/wolf1.off $T/wolf2.off -o fp --json --keep-going
run fingerprint $T/wolf0.off $H/horse_ref.obj -o fpx
run fingerprint $R/bun_zipper_res3.ply -o ms --rho 0.02,0.04 --json
run compare fp/bun_zipper_res3.fp fp/bun_zipper_res4.fp --json
run compare fp/bun_zipper_res3.fp fp/bun_zipper_res4.fp
run compare ms/bun_zipper_res3.fp ms/bun_zipper_res3.fp --json
run matrix fp/bun_zipper_res3.fp fp/bun_zipper_res4.fp fp/bun_zipper_res2.fp fp/wolf1.fp --json --csv m.csv
run matrix fp/bun_zipper_res3.fp fp/bun_zipper_res4.fp fp/bun_zipper_res2.fp fp/wolf1.fp
run matrix $R/bun_zipper_res3.ply $R/bun_zipper_res4.ply $T/wolf0.off --score verified --json -q
run matrix $R/bun_zipper_res3.ply nosuch.ply $R/bun_zipper_res4.ply fp/nosuch.fp --keep-going --json -q
run matrix $R/bun_zipper_res3.ply fp/bun_zipper_res2.fp --json -q
run matrix fp/wolf0.fp fp/bun_zipper_res2.fp --json -q
run exact $R/bun_zipper_res4.ply $R/bun_zipper_res3.ply --json
run info fp/wolf0.fp --json
run info fp/wolf0.fp
run fingerprint $R/bun_zipper_res3.ply --fragile -o frag -q
run verify frag/bun_zipper_res3.fp $R/bun_zipper_res3.ply --json
run verify frag/bun_zipper_res3.fp $R/bun_zipper_res4.ply
run overlap $SC/bun000.ply $SC/bun045.ply --json
run overlap $SC/bun000.ply $SC/bun045.ply -o ov
run fingerprint $SC/bun000.ply $SC/bun045.ply -o scanfp -q
run overlap scanfp/bun000.fp scanfp/bun045.fp --json
run matrix scanfp/bun000.fp scanfp/bun045.fp --score verified --json
run fragments $SC/bun000.ply $SC/bun045.ply --json
run fragments $SC/bun000.ply $SC/bun045.ply
run align $SC/bun000.ply $SC/bun045.ply $SC/bun315.ply -o al --json -q
cat al/log.tsv >> log
run align $SC/bun000.ply $SC/bun000.ply -o al2
run db init db.sqlite --normalize diagonal
run db add db.sqlite fp/bun_zipper_res3.fp fp/bun_zipper_res4.fp
run db add db.sqlite $R/bun_zipper_res3.ply $R/bun_zipper_res4.ply $H/horse_ref.obj $T/wolf0.off $T/wolf1.off $H/horse-01.obj --labels $D/labels.tsv -q
run db add db.sqlite $R/bun_zipper_res2.ply nosuch.off --keep-going -q
run db list db.sqlite --json
run db info db.sqlite --json
run db query db.sqlite $T/wolf2.off --json
run db query db.sqlite $T/wolf2.off --method exhaustive --top 3
run evaluate db.sqlite --json
run embed db.sqlite --csv e.csv --png e.png
cat e.csv >> log
run db remove db.sqlite nosuch
run compare nosuch.fp fp/wolf0.fp
run info $R/README
run fingerprint $R/README
run fingerprint $R/bun_zipper_res4.ply --delta 0.5
run compare fp/wolf0.fp frag/bun_zipper_res3.fp
run compare fp/wolf0.fp fp/wolf1.fp
run overlap ms/bun_zipper_res3.fp fp/bun_zipper_res3.fp
run exact $T/wolf0.off $T/wolf1.off --rho 10,20
run db init db2.sqlite
run db init db2.sqlite --delta 0.01 --rho 0.1 --threshold 0.5
run db add db2.sqlite fp/wolf0.fp
run fingerprint $R/bun_zipper_res4.ply --delta 0.00001 -q
