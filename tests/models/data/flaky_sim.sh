#!/bin/sh
# A deliberately unreliable "simulator" for the command-model tests.
# Input: id,x,mode. Output: id,y,z with y = 2x and z = x^2, except:
#   mode 1: the process crashes (exit 3) when this design is in the batch
#   mode 2: it hangs past any sensible timeout
#   mode 3: it prints garbage instead of y for this design
#   mode 4: it drops this design's row
#   mode 5: it reports NaN for z
#   mode 6: it reports an error message for this design
in="$1"; out="$2"
awk -F, 'NR > 1 && $3 == 1 { exit 1 }' "$in" || { echo "simulated crash" >&2; exit 3; }
if awk -F, 'NR > 1 && $3 == 2 { found = 1 } END { exit !found }' "$in"; then sleep 30; fi
awk -F, 'BEGIN { OFS = "," }
  NR == 1 { print "id", "y", "z", "error"; next }
  $3 == 3 { print $1, "garbage", $2 * $2, ""; next }
  $3 == 4 { next }
  $3 == 5 { print $1, 2 * $2, "nan", ""; next }
  $3 == 6 { print $1, "", "", "mesh failed"; next }
  { printf "%s,%.17g,%.17g,\n", $1, 2 * $2, $2 * $2 }' "$in" > "$out"
