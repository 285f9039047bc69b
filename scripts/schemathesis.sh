#!/usr/bin/env bash
# schemathesis (PyPI) against a real server's OpenAPI document, every check on,
# with the few relaxations scripts/schemathesis.toml lists and explains. The
# run fails on any finding: a server error, or a contract mismatch (a status,
# content type, header or constraint the document does not state).
# Usage: scripts/schemathesis.sh SCHEMATHESIS_BIN TASKSTUDIO_BIN
set -euo pipefail
st=$(realpath "$1")
config=$(realpath "$(dirname "$0")/schemathesis.toml")
bin=$(realpath "$2")
data=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
# With an account, so every route answers as it does for a signed-in
# administrator (and a user created by the run cannot lock the run out).
printf 'schemathesis-admin\n' | "$bin" user add admin --admin --password-stdin --data-dir "$data" >/dev/null
"$bin" serve --addr "127.0.0.1:$port" --data-dir "$data" --web-dir /nonexistent >"$data.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null; rm -rf "$data" "$data.log" "$data.out"' EXIT
for _ in $(seq 1 240); do
  curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break
  sleep 0.25
done
base="http://127.0.0.1:$port/api/v1"
cookie=$(curl -sf -i -X POST -H 'content-type: application/json' \
  -d '{"username":"admin","password":"schemathesis-admin"}' "$base/auth/login" |
  sed -n 's/^[Ss]et-[Cc]ookie: *\([^;]*\).*/\1/p' | tr -d '\r')
token=$(curl -sf -X POST -H "cookie: $cookie" -H 'content-type: application/json' \
  -d '{"name":"schemathesis"}' "$base/auth/tokens" |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["token"])')
set +e
# schemathesis keeps its cache in the working folder: run it in the scratch one.
cd "$data"
"$st" --config-file "$config" run "$base/openapi.json" -H "Authorization: Bearer $token" --checks all --max-examples 5 --seed 1 \
  --workers 2 --no-color >"$data.out" 2>&1
status=$?
set -e
sed -n '/^=* SUMMARY/,$p' "$data.out"
if [ "$status" -ne 0 ]; then
  sed -n '/^=* FAILURES/,/^=* SUMMARY/p' "$data.out" | head -200
  echo "schemathesis: the API and its document disagree, or the server failed (see above)"
  exit 1
fi
echo "schemathesis: no finding"
