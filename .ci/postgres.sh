#!/usr/bin/env bash
# Start a private PostgreSQL server for the study tests (two study drivers sharing one study).
# Installs Debian's postgresql when absent; prints the server's URL on stdout, nothing else.
# Usage: eval "$(.ci/postgres.sh)"   (exports OFFHIGHWAY_TEST_POSTGRES_URL)
set -euo pipefail
PORT="${OFFHIGHWAY_PG_PORT:-55432}"
DATA="${OFFHIGHWAY_PG_DATA:-/tmp/offhighway-pg}"
bindir() { ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1; }
if [ -z "$(bindir)" ]; then
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql) >/dev/null 2>&1 \
    || { echo "echo 'CI: could not install postgresql' >&2"; exit 0; }
fi
BIN="$(bindir)"
# the server refuses to run as root: run it as the postgres user (created by the package) when root
RUNAS=()
if [ "$(id -u)" = "0" ]; then
  id postgres >/dev/null 2>&1 || useradd --system --no-create-home postgres
  RUNAS=(su postgres -s /bin/sh -c)
fi
run() { if [ ${#RUNAS[@]} -gt 0 ]; then "${RUNAS[@]}" "$*"; else sh -c "$*"; fi; }
if ! run "$BIN/pg_ctl -D $DATA status" >/dev/null 2>&1; then
  if [ ! -f "$DATA/PG_VERSION" ]; then          # a new cluster only where there is none
    mkdir -p "$DATA"
    [ ${#RUNAS[@]} -gt 0 ] && chown postgres "$DATA"
    run "$BIN/initdb -D $DATA -U postgres --auth=trust" >/dev/null
  fi
  run "$BIN/pg_ctl -D $DATA -o '-p $PORT -k /tmp -c listen_addresses=127.0.0.1' -l $DATA/server.log -w start" >/dev/null
fi
run "$BIN/psql -h 127.0.0.1 -p $PORT -U postgres -tAc \"SELECT 1 FROM pg_database WHERE datname='offhighway_test'\"" \
  | grep -q 1 || run "$BIN/createdb -h 127.0.0.1 -p $PORT -U postgres offhighway_test"
echo "export OFFHIGHWAY_TEST_POSTGRES_URL=postgresql://postgres@127.0.0.1:$PORT/offhighway_test"
