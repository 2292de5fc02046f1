#!/usr/bin/env bash
# Scaling sweep: cindy against the kairos binary (and optionally a plain
# FF-heuristic GBFS configuration of cindy) on problems of any size,
# interleaved per problem in one run, every plan checked by VAL.
#
#   benches/scaling.sh OUT.csv PROBLEM_LIST
#
# PROBLEM_LIST has one "SET DOMAIN_FILE PROBLEM_FILE" per line (SET is a
# free label such as ipc or ipc-large). Environment:
#   CINDY_BIN     cindy binary (default target/release/cindy)
#   TIMEOUT       seconds per run (default 10)
#   MEMORY        MB per run (default 4096)
#   ENGINES       space-separated, of: cindy cindy-base kairos (default "cindy kairos")
#   CINDY_BASE_BIN  the second cindy binary for cindy-base
#   CINDY_FLAGS   extra flags for every cindy run (e.g. --no-polish: the first plan only)
#   BUDGET        stop starting problems after this many seconds in total (default 3600)
#   PEERS_VENV    where kairos and VAL live (default /tmp/peers-venv)
#
# One CSV row per (problem, engine): set, domain, problem, engine, ground
# actions, facts, status (solved / invalid / none), seconds to the first
# plan (process wall clock; cindy's own "found after" figure beside it),
# makespan (VAL's value when the metric is the makespan, else the plan's
# last end), expanded, evaluated and states per second (cindy only).
set -uo pipefail
OUT="${1:?usage: scaling.sh OUT.csv PROBLEM_LIST}"
LIST="${2:?usage: scaling.sh OUT.csv PROBLEM_LIST}"
HERE="$(cd "$(dirname "$0")/.." && pwd)"
CINDY="${CINDY_BIN:-$HERE/target/release/cindy}"
BASE="${CINDY_BASE_BIN:-}"
read -r -a CINDY_EXTRA <<< "${CINDY_FLAGS:-}"
T="${TIMEOUT:-10}"
MEM="${MEMORY:-4096}"
ENGINES="${ENGINES:-cindy kairos}"
BUDGET="${BUDGET:-3600}"
VENV="${PEERS_VENV:-/tmp/peers-venv}"
VALIDATE=/work/shared/tools/peers/validate.sh
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
echo "set,domain,problem,engine,actions,facts,status,seconds,found_s,makespan,expanded,evaluated,states_per_s" > "$OUT"
start=$(date +%s)

makespan_of() { # last end time of an IPC plan
  awk -F'[:\\[\\]]' '/^[ ]*[0-9.]+[ ]*:/ { t=$1+0; d=($3==""?0:$3+0); if (t+d>m) m=t+d } END { if (NR) printf "%.3f", m }' "$1"
}

while read -r set dom prob; do
  [ -z "$set" ] && continue
  if (( $(date +%s) - start > BUDGET )); then echo "budget reached" >&2; break; fi
  name="$(basename "$(dirname "$prob")")"
  pname="$(basename "$prob" .pddl)"
  sizes="$(timeout 60 "$CINDY" ground "$dom" "$prob" --stats 2>/dev/null | sed -n 's/^; *//p' | tr '\n' ' ')"
  actions="$(echo "$sizes" | grep -o "ground actions [0-9]*" | awk "{print \$3}")"
  facts="$(echo "$sizes" | grep -o ', facts [0-9]*' | awk '{print $3}')"
  for eng in $ENGINES; do
    plan="$WORK/plan"; rm -f "$plan" "$WORK"/kout*
    t0=$(date +%s.%N)
    case "$eng" in
      cindy|cindy-base)
        bin="$CINDY"; [ "$eng" = cindy-base ] && bin="$BASE"
        timeout $((T + 10)) "$bin" plan "$dom" "$prob" --timeout "$T" --memory "$MEM" \
          --output "$plan" "${CINDY_EXTRA[@]}" > "$WORK/stdout" 2>/dev/null ;;
      kairos)
        timeout $((T + 10)) "$VENV/bin/kairos" solve "$dom" "$prob" --timeout "$T" --threads 1 \
          --no-anytime --memory "$MEM" --output "$WORK/kout" > /dev/null 2>&1
        last="$(ls "$WORK"/kout* 2>/dev/null | sort -t. -k2 -n | tail -1)"
        [ -n "$last" ] && cp "$last" "$plan" ;;
    esac
    secs=$(echo "$(date +%s.%N) - $t0" | bc)
    found="" ; exp="" ; ev="" ; sps=""
    if [ "${eng#cindy}" != "$eng" ]; then
      found="$(grep -o 'found after [0-9.]*' "$WORK/stdout" | tail -1 | awk '{print $3}')"
      line="$(grep -E 'expanded' "$WORK/stdout" | tail -1)"
      exp="$(echo "$line" | grep -o '[0-9]* expanded' | head -1 | cut -d' ' -f1)"
      ev="$(echo "$line" | grep -o '[0-9]* evaluated' | head -1 | cut -d' ' -f1)"
      total="$(grep -o 'after [0-9.]* s' "$WORK/stdout" | tail -1 | awk '{print $2}')"
      if [ -n "$ev" ] && [ -n "$total" ]; then sps=$(echo "scale=1; $ev / ($total + 0.0001)" | bc); fi
    fi
    status=none; mk=""
    if [ -s "$plan" ] && grep -q ':' "$plan"; then
      if v="$(timeout 120 "$VALIDATE" "$dom" "$prob" "$plan" 2>/dev/null)"; then
        status=solved; mk="$(makespan_of "$plan")"
      else
        status=invalid
        # validate.sh can reject a valid plan (it greps VAL's output through
        # a pipe under pipefail): ask VAL itself before counting it invalid.
        out="$(timeout 120 "$VENV/bin/Validate" -t 0.001 "$dom" "$prob" "$plan" 2>&1)"
        if grep -q '^Plan valid' <<< "$out"; then status=solved; mk="$(makespan_of "$plan")"; fi
      fi
    fi
    echo "$set,$name,$pname,$eng,$actions,$facts,$status,$secs,$found,$mk,$exp,$ev,$sps" >> "$OUT"
  done
done < "$LIST"
