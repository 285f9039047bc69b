#!/usr/bin/env bash
# schemathesis (PyPI) against a real server's OpenAPI document, every check on.
# The run fails on any server error (ST101, a 5xx the API should have answered
# with a 4xx); the other checks' findings (contract mismatches) are printed
# with their count, and are the open work of issue 15's contract item.
# Usage: scripts/schemathesis.sh SCHEMATHESIS_BIN TASKSTUDIO_BIN
set -euo pipefail
st=$(realpath "$1")
bin=$(realpath "$2")
data=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$bin" serve --addr "127.0.0.1:$port" --data-dir "$data" --web-dir /nonexistent >"$data.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null; rm -rf "$data" "$data.log" "$data.out"' EXIT
for _ in $(seq 1 240); do
  curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break
  sleep 0.25
done
set +e
# schemathesis keeps its cache in the working folder: run it in the scratch one.
cd "$data"
"$st" run "http://127.0.0.1:$port/api/v1/openapi.json" --checks all --max-examples 5 --seed 1 \
  --workers 2 --no-color >"$data.out" 2>&1
set -e
sed -n '/^=* SUMMARY/,$p' "$data.out"
if grep -q 'ST101' "$data.out"; then
  sed -n '/ST101/,+12p' "$data.out" | head -60
  echo "schemathesis: the server answered with a server error (see above)"
  exit 1
fi
echo "schemathesis: no server error"
