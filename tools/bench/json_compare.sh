#!/usr/bin/env bash
# stinr's JSON (src/core/json.*) against nlohmann-json (Debian: nlohmann-json3-dev): the time to
# write and read back a run record, and the compile time of a file that includes each header
# (docs/architecture.md, "Own code or a packaged library"). Usage: tools/bench/json_compare.sh
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$here/../../src
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ -e /usr/include/nlohmann/json.hpp ] || { echo "needs nlohmann-json3-dev" >&2; exit 2; }
g++ -std=c++17 -O2 -I"$src" "$here/json_ours.cpp" "$src/core/json.cpp" -o "$tmp/ours"
g++ -std=c++17 -O2 "$here/json_nlohmann.cpp" -o "$tmp/nl"
for i in 1 2 3; do "$tmp/ours"; "$tmp/nl"; done
printf '#include "core/json.hpp"\nstd::string f(double x) { stinr::Json j = stinr::Json::object(); j.set("x", x); return j.dump(); }\n' >"$tmp/a.cpp"
printf '#include <nlohmann/json.hpp>\nstd::string f(double x) { nlohmann::ordered_json j; j["x"] = x; return j.dump(2); }\n' >"$tmp/b.cpp"
for t in a b; do
  s=$(date +%s.%N); g++ -std=c++17 -O2 -I"$src" -c "$tmp/$t.cpp" -o "$tmp/$t.o"; e=$(date +%s.%N)
  awk -v s="$s" -v e="$e" -v n="$([ $t = a ] && echo ours || echo nlohmann)" 'BEGIN { printf "compile %s: %.2f s\n", n, e - s }'
done
