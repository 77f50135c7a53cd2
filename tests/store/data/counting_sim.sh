#!/bin/sh
# A simulator that counts its work: y = 2 x, z = x^2 for input columns id,x,w,
# after SECONDS of sleep per call; it appends one line per design to LOGDIR/log.
#   counting_sim.sh LOGDIR SECONDS INPUT OUTPUT
log="$1/log"; pause="$2"; in="$3"; out="$4"
sleep "$pause"
awk -F, 'NR > 1 { print $1 }' "$in" >> "$log"
awk -F, 'BEGIN { OFS = "," }
  NR == 1 { print "id", "y", "z"; next }
  { printf "%s,%.17g,%.17g\n", $1, 2 * $2, $2 * $2 }' "$in" > "$out"
