#!/usr/bin/env bash
# States per second against task size: each binary/configuration runs the
# same node-bounded search (--nodes N --no-polish: the concurrent lazy
# first phase only) on each problem; the CSV gives ground actions, facts,
# evaluated states and evaluations per second of search (the time after
# grounding: the planner's own clock, which starts after grounding).
#
#   benches/states_per_second.sh OUT.csv PROBLEM_LIST CONFIG...
#
# PROBLEM_LIST as for scaling.sh ("SET DOMAIN PROBLEM" lines). Each CONFIG
# is NAME=BINARY[:FLAGS], e.g. cindy=target/release/cindy
# ff=target/release/cindy:--length-only (the plain FF-heuristic GBFS:
# lazy, preferred operators, no makespan estimate). NODES (default 1000).
set -uo pipefail
OUT="${1:?usage}"; LIST="${2:?usage}"; shift 2
N="${NODES:-1000}"
echo "set,domain,problem,config,actions,facts,evaluated,search_s,evals_per_s" > "$OUT"
while read -r set dom prob; do
  [ -z "$set" ] && continue
  name="$(basename "$(dirname "$prob")")"; pname="$(basename "$prob" .pddl)"
  first="${1#*=}"; first="${first%%:*}"
  g="$(timeout 60 "$first" ground "$dom" "$prob" --stats 2>/dev/null | grep '^; ')"
  actions="$(echo "$g" | grep -o 'ground actions [0-9]*' | awk '{print $3}')"
  facts="$(echo "$g" | grep -o ', facts [0-9]*' | awk '{print $3}')"
  gsec="$(echo "$g" | grep -o 'total [0-9.]*' | awk '{print $2}')"
  for c in "$@"; do
    cname="${c%%=*}"; rest="${c#*=}"; bin="${rest%%:*}"; flags=""
    [ "$rest" != "$bin" ] && flags="${rest#*:}"
    o="$(timeout 120 "$bin" plan "$dom" "$prob" --nodes "$N" --no-polish --timeout 60 $flags 2>/dev/null | grep '^;')"
    ev="$(echo "$o" | grep -o '[0-9]* evaluated' | tail -1 | awk '{print $1}')"
    t="$(echo "$o" | grep -oE '(found|after) [0-9.]+ s' | tail -1 | awk '{print $2}')"
    st=""; eps=""
    if [ -n "$ev" ] && [ -n "$t" ]; then
      st="$t"; eps=$(echo "scale=1; $ev / ($st + 0.0001)" | bc -l)
    fi
    echo "$set,$name,$pname,$cname,$actions,$facts,$ev,$st,$eps" >> "$OUT"
  done
done < "$LIST"
