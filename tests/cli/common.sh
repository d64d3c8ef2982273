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
# edit_json FILE 'PYTHON': runs PYTHON on the file's object `j` and writes it back, sealed again
# as stinr seals shard.json and a video summary (the CRC-32 of the text before its "crc32" key),
# so that a test reaches the range checks behind the seal. Without a seal it stays unsealed.
edit_json() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys, zlib
path, edit = sys.argv[1], sys.argv[2]
j = json.load(open(path))
sealed = "crc32" in j
j.pop("crc32", None)
exec(edit)
body = json.dumps(j, indent=2)
text = body[:-2] + ',\n  "crc32": "%08x"\n}\n' % zlib.crc32(body.encode()) if sealed else body + "\n"
open(path, "w").write(text)
PY
}
