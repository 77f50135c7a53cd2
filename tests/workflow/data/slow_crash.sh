#!/bin/sh
# The crash2d QoIs through the command protocol, slowly (0.1 s per batch),
# so that a test can kill a workflow while it samples.
sleep 0.1
awk -F, 'BEGIN { OFS = ","; m = 2000; v0 = 15.6 }
  NR == 1 { print "id", "E_rem", "a_max", "order"; next }
  { printf "%s,%.17g,%.17g,%.17g\n", $1, 0.5*m*v0*v0 - 0.3*($2 + $3), $3/m, $2 - $3 }' "$1" > "$2"
