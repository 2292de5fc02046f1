#!/bin/sh
# Belief-engine benchmarks against peers, in one run.
#
# Installs the peers from Debian (SWI-Prolog for tabling, gringo for the
# `clingo` binary, CLIPS), then runs `cargo bench --bench logic_bench`,
# which also runs crepe (compiled Rust Datalog, a dev-dependency) in
# process. Prints one markdown table with medians of wall and CPU time
# (user + system; cindy and crepe per thread, peers as waited-for children)
# and peer/cindy ratios of both.
#
#   LOGIC_BENCH_REPEAT=5 benches/logic_peers.sh        # more repeats
#   LOGIC_BENCH_ONLY=graphs|beliefs benches/logic_peers.sh
#   LOGIC_BENCH_WORKLOAD=chain|random|sg               # one graph workload
#   LOGIC_BENCH_TREE_NODES=2047 benches/logic_peers.sh  # sg tree size (10000)
#   LOGIC_BENCH_SG_REPEAT=3                             # sg runs (default 1)
#   LOGIC_BENCH_PEER_SCALE=5      # peer timeout: this many times cindy's wall time
#   LOGIC_BENCH_PEER_TIMEOUT=120   # ... but at least this many seconds
#   LOGIC_BENCH_PEER_MEM_GB=10     # memory limit per peer run
set -eu
cd "$(dirname "$0")/.."
need=""
command -v swipl >/dev/null 2>&1 || need="$need swi-prolog-nox"
command -v clingo >/dev/null 2>&1 || need="$need gringo"
command -v clips >/dev/null 2>&1 || need="$need clips"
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
printf 'clips: %s\n' "$(dpkg-query -W -f '${Version}' clips 2>/dev/null || echo unknown)"
exec cargo bench --bench logic_bench
