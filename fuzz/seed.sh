#!/bin/sh
# Seeds the fuzz corpora (fuzz/corpus/<target>/, not committed) from the shipped files:
#   spec:  vehicles/*.toml as they are, and each with its fuel map CSV inlined (so that
#          validation runs to the end from a spec that names no other file);
#   cycle: cycles/*.csv, their first 60 s, and a few small cycles in other shapes.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
spec="$here/corpus/spec"
cycle="$here/corpus/cycle"
mkdir -p "$spec" "$cycle"

# The fuel map CSV as the inline `speed_rpm`, `torque_nm`, `fuel_g_s` of [engine.fuel_map].
inline_map() {
    awk -F, '
        /^[[:space:]]*#/ || NF == 0 { next }
        !header { header = 1; t = $2; for (i = 3; i <= NF; i++) t = t ", " $i; next }
        { s = s (n ? ", " : "") $1; r = $2; for (i = 3; i <= NF; i++) r = r ", " $i; rows[n++] = r }
        END {
            print "speed_rpm = [" s "]"
            print "torque_nm = [" t "]"
            print "fuel_g_s = ["
            for (i = 0; i < n; i++) print "  [" rows[i] "],"
            print "]"
        }' "$1"
}

for f in "$root"/vehicles/*.toml; do
    stem=$(basename "$f" .toml)
    cp "$f" "$spec/$stem.toml"
    csv=$(sed -n 's/^csv = "\([^"]*\)".*/\1/p' "$f")
    map=$(inline_map "$(dirname "$f")/$csv")
    awk -v map="$map" '/^csv = "/ { print map; next } { print }' "$f" > "$spec/${stem}_inline_map.toml"
done

for f in "$root"/cycles/*.csv; do
    stem=$(basename "$f" .csv)
    cp "$f" "$cycle/$stem.csv"
    head -n 62 "$f" > "$cycle/${stem}_60s.csv"
done
printf 'time_s,speed_m_s\n0,0\n0.5,1\n2.5,3\n' > "$cycle/m_s_half_steps.csv"
printf 'time_s,speed_kmh,phase\n0,0,a\n1,3.6,a\n2,7.2,b\n3,0,b\n' > "$cycle/phases.csv"
printf '# comment\ntime_s , speed_kmh\n 0 , 0 \n1,5\n2,0\n' > "$cycle/comment_trim.csv"
echo "seeded $(ls "$spec" | wc -l) specs and $(ls "$cycle" | wc -l) cycles under $here/corpus"
