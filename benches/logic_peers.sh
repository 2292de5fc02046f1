#!/bin/sh
# Belief-engine benchmarks against peers, in one run.
#
# Installs the peers from Debian (SWI-Prolog for tabling, gringo for the
# `clingo` binary), then runs `cargo bench --bench logic_bench`,
# which also runs crepe (compiled Rust Datalog, a dev-dependency) in
# process. Prints one markdown table with medians and peer/cindy ratios.
#
#   LOGIC_BENCH_REPEAT=5 benches/logic_peers.sh        # more repeats
#   LOGIC_BENCH_ONLY=graphs|beliefs benches/logic_peers.sh
#   LOGIC_BENCH_TREE_DEPTH=11 benches/logic_peers.sh   # bigger sg tree
set -eu
cd "$(dirname "$0")/.."
need=""
command -v swipl >/dev/null 2>&1 || need="$need swi-prolog-nox"
command -v clingo >/dev/null 2>&1 || need="$need gringo"
if [ -n "$need" ]; then
    if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -qq
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $need
fi
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
for tool in swipl clingo; do
    printf '%s: ' "$tool"; "$tool" --version 2>&1 | head -1
done
exec cargo bench --bench logic_bench
