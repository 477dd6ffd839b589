#!/bin/sh
# Decode every golden stream with the Python reference decoder and compare the three hashes
# of tests/data/golden/MANIFEST. Exit status 1 on any mismatch or unsupported codec.
here=$(cd "$(dirname "$0")" && pwd)
exec /usr/bin/python3 "$here/decode.py" --golden "${1:-$here/../../tests/data/golden}"
