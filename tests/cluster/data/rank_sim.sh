#!/bin/sh
# A simulator for the MPI tests: y = 2 x, z = x^2 for input columns id,x,w,
# after SECONDS of sleep per call. With FAILURES = fail, designs with x > 0.85
# fail with a reason (the error column), designs with w < 0.1 get no row (a
# missing result); with ok, every design succeeds; with broken, the whole
# run fails (exit 1: "licence server not reachable").
# It appends "RANK,x,w" per design to LOGDIR/log, RANK being the MPI rank
# it runs on ("none" outside mpirun).
#   rank_sim.sh LOGDIR SECONDS FAILURES INPUT OUTPUT
log="$1/log"; pause="$2"; failures="$3"; in="$4"; out="$5"
[ "$failures" = broken ] && { echo "licence server not reachable" >&2; exit 1; }
sleep "$pause"
awk -F, -v rank="${OMPI_COMM_WORLD_RANK:-none}" 'NR > 1 { print rank "," $2 "," $3 }' "$in" >> "$log"
awk -F, -v failures="$failures" 'BEGIN { OFS = "," }
  NR == 1 { print "id", "y", "z", "error"; next }
  failures == "fail" && $3 < 0.1 { next }
  failures == "fail" && $2 > 0.85 { printf "%s,,,x beyond the test rig\n", $1; next }
  { printf "%s,%.17g,%.17g,\n", $1, 2 * $2, $2 * $2 }' "$in" > "$out"
