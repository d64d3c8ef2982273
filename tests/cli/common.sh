# Sourced by the command-line test scripts (robustness.sh, outputs.sh) after `set -u`, with the
# script's arguments: STINR TMPDIR. Sets S (stinr) and T (a fresh scratch folder, the current
# one), and the counters with ok / bad, which the script reports at its end.
S=$1
T=$2
rm -rf "$T" && mkdir -p "$T" && cd "$T" || exit 1
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
