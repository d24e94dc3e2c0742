#!/usr/bin/env bash
# with_pg_cluster.sh COMMAND [ARGS...]: runs COMMAND against a throwaway PostgreSQL cluster.
#
# initdb into a fresh temp dir, the server listening on a unix socket in that dir only (no TCP:
# listen_addresses=''), COMMAND run with APMAP_TEST_PG_CONNINFO set, the cluster stopped and the
# dir removed at the end — also when COMMAND fails or the script is interrupted (trap).
# initdb refuses to run as root (CI runs as root), so as root the cluster runs as the `postgres`
# user the Debian package creates (runuser), in a dir that user owns; as anyone else directly.
# Exit 77 (ctest SKIP_RETURN_CODE) only when the server binaries are absent.
set -euo pipefail

bindir=${APMAP_PG_BINDIR:-}
if [ -z "$bindir" ]; then
  for d in /usr/lib/postgresql/*/bin; do
    [ -x "$d/initdb" ] && [ -x "$d/pg_ctl" ] && bindir=$d
  done
fi
if [ -z "$bindir" ] || [ ! -x "$bindir/initdb" ] || [ ! -x "$bindir/pg_ctl" ]; then
  echo "SKIP: PostgreSQL server binaries (initdb, pg_ctl) not found under /usr/lib/postgresql;" \
    "install Debian's postgresql package (scripts/bootstrap) or set APMAP_PG_BINDIR"
  exit 77
fi

dir=$(mktemp -d "${TMPDIR:-/tmp}/apmap_pg.XXXXXX")
as=()
if [ "$(id -u)" -eq 0 ]; then
  if ! id postgres >/dev/null 2>&1; then
    echo "error: running as root needs the 'postgres' user (Debian's postgresql package) for initdb"
    rm -rf "$dir"
    exit 1
  fi
  chown postgres: "$dir"
  as=(runuser -u postgres --)
fi

cleanup() {
  if [ -f "$dir/data/postmaster.pid" ]; then
    "${as[@]}" "$bindir/pg_ctl" -D "$dir/data" -m fast -w -t 30 stop >/dev/null 2>&1 ||
      "${as[@]}" "$bindir/pg_ctl" -D "$dir/data" -m immediate stop >/dev/null 2>&1 || true
  fi
  rm -rf "$dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --no-sync: a throwaway cluster needs no fsync of its template files (the server itself runs
# with fsync and synchronous_commit on).
if ! "${as[@]}" "$bindir/initdb" -D "$dir/data" -U postgres -A trust -E UTF8 --no-locale --no-sync \
  >"$dir/initdb.log" 2>&1; then
  echo "error: initdb failed:"
  cat "$dir/initdb.log"
  exit 1
fi
if ! "${as[@]}" "$bindir/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
  -o "-c listen_addresses='' -k $dir -c max_connections=100" start >/dev/null; then
  echo "error: the PostgreSQL server did not start:"
  cat "$dir/server.log"
  exit 1
fi
echo "with_pg_cluster: PostgreSQL $("$bindir/pg_ctl" --version | awk '{print $3}') on unix socket $dir"

export APMAP_TEST_PG_CONNINFO="host=$dir user=postgres dbname=postgres"
export APMAP_TEST_PG_SOCKET_DIR="$dir"
status=0
"$@" || status=$?
exit $status
