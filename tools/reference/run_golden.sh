#!/bin/sh
# Decode every golden stream of DIR (default tests/data/golden, format version 1; ctest also runs
# it on tests/data/golden/v2) with the Python reference decoder and compare the three hashes
# of DIR/MANIFEST. Exit status 1 on any mismatch or unsupported feature.
here=$(cd "$(dirname "$0")" && pwd)
exec /usr/bin/python3 "$here/decode.py" --golden "${1:-$here/../../tests/data/golden}"
