#!/bin/sh
# The Java types (haystack_msgs.jar, for lcm-spy) decode what `haystack run --lcm` publishes: a
# run written to a log by LCM's file provider, read back by DecodeLog.java.
# Arguments: haystack, lcm.jar, haystack_msgs.jar, the insertion scene, a scratch folder.
set -eu
haystack="$1" lcm_jar="$2" types_jar="$3" scene="$4" dir="$5"
rm -rf "$dir" && mkdir -p "$dir"
"$haystack" run "$scene" --steps 3 --lcm "file://$dir/run.lcm?mode=w" --lcm-rate 0 -q
javac -nowarn -cp "$lcm_jar:$types_jar" -d "$dir" "$(dirname "$0")/DecodeLog.java"
java -cp "$lcm_jar:$types_jar:$dir" DecodeLog "$dir/run.lcm" > "$dir/decoded.txt"
cat "$dir/decoded.txt"
grep -q "^needle step 3 frames [0-9]* status inserting$" "$dir/decoded.txt"
grep -q "^surface /AbdominalWall/dofs triangles [1-9]" "$dir/decoded.txt"
grep -q "^needle states 3, surface inits 4$" "$dir/decoded.txt"
