#!/usr/bin/env bash
# End to end on PostgreSQL (run by with_pg_cluster.sh, which sets APMAP_TEST_PG_CONNINFO):
# keys add --postgres, serve --postgres --no-worker, the simulated survey posted as three phones,
# a crashed worker's lease on every job, three concurrent `apmap worker --once` processes (they
# wait for the lease to expire and reclaim), then the served map must be `apmap locate`
# on the same rows (positions within 1 cm) and no job may be left. Also: a bad conninfo is exit
# 1. Loopback only; the server is stopped at the end (trap).
# Usage: pg_worker_cli.sh APMAP_BINARY
set -euo pipefail
apmap=$1
pg=${APMAP_TEST_PG_CONNINFO:?run through tests/storage/with_pg_cluster.sh}
work=$(mktemp -d)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# Command-line errors are exit 2: no store, two stores.
expect_exit() {  # expect_exit CODE REGEX ARGS...: the exit status and a stderr line
  local want=$1 regex=$2 got=0
  shift 2
  "$apmap" "$@" >/dev/null 2>"$work/cli.err" || got=$?
  if [ "$got" -ne "$want" ] || ! grep -qE -- "$regex" "$work/cli.err"; then
    echo "apmap $*: exit $got (want $want), stderr:"
    cat "$work/cli.err"
    exit 1
  fi
}
expect_exit 2 "--postgres is required" worker --once
expect_exit 2 "give one store" serve --db "$work/x.db" --postgres "$pg"
expect_exit 2 "give one store" keys add --db "$work/x.db" --postgres "$pg" --name a --role admin
expect_exit 2 "--lease" worker --postgres "$pg" --lease 0

# A bad conninfo is a failed run (exit 1) with the reason.
status=0
"$apmap" worker --postgres "host=$work/nowhere dbname=none" --once 2>"$work/bad.err" || status=$?
[ "$status" -eq 1 ] || { echo "bad conninfo: exit $status, expected 1"; cat "$work/bad.err"; exit 1; }
grep -q "postgres" "$work/bad.err" || { echo "bad conninfo: no reason"; cat "$work/bad.err"; exit 1; }

admin=$("$apmap" keys add --postgres "$pg" --name root --role admin 2>/dev/null)
reader=$("$apmap" keys add --postgres "$pg" --name viewer --role reader 2>/dev/null)
phones=()
for p in 0 1 2; do
  phones+=("$("$apmap" keys add --postgres "$pg" --name "phone$p" --role contributor 2>/dev/null)")
done
"$apmap" serve --postgres "$pg" --no-worker --listen 127.0.0.1:0 --rate 100000 --burst 100000 \
  >"$work/serve.out" 2>"$work/serve.err" &
server_pid=$!
for _ in $(seq 1 300); do grep -q '^listening on' "$work/serve.out" && break; sleep 0.1; done
url=$(sed -n 's/^listening on //p' "$work/serve.out")
[ -n "$url" ] || { echo "server did not start"; cat "$work/serve.err"; exit 1; }
get() { curl -sSf -H "Authorization: Bearer $1" "${@:2}"; }
get "$admin" -o /dev/null -H 'Content-Type: application/json' \
  -d '{"id":"office","origin":{"lat":55.7105,"lon":13.21}}' "$url/v1/sites"

"$apmap" simulate survey -o "$work/survey.csv" --truth "$work/truth.csv" >/dev/null 2>&1
rows=$(($(wc -l <"$work/survey.csv") - 1))
part=$(((rows + 2) / 3))
for p in 0 1 2; do
  { head -n 1 "$work/survey.csv"; tail -n +2 "$work/survey.csv" |
    sed -n "$((p * part + 1)),$(((p + 1) * part))p"; } >"$work/phone$p.csv"
  answer=$(get "${phones[$p]}" -H 'Content-Type: text/csv' -H "Idempotency-Key: survey-$p" \
    --data-binary @"$work/phone$p.csv" "$url/v1/sites/office/measurements")
  grep -q '"rejected":0' <<<"$answer" || { echo "phone $p: $answer"; exit 1; }
done
status_json=$(get "$reader" "$url/v1/sites/office/status")
grep -q '"pending_jobs":0' <<<"$status_json" && { echo "no jobs after ingest: $status_json"; exit 1; }

# A worker that crashed holding every job: its lease (3 s from now) must expire before anyone
# else takes them, and then they are reclaimed.
jobs=$(psql "$pg" -qAtc "UPDATE jobs SET lease_owner = 'crashed',
  lease_until_s = extract(epoch FROM now()) + 3 RETURNING 1" | wc -l)
[ "$jobs" -ge 6 ] || { echo "expected >= 6 jobs, got $jobs"; exit 1; }

# Three workers at once, as on three hosts; each exits when no job is left.
pids=()
for w in 0 1 2; do
  "$apmap" worker --postgres "$pg" --once --poll 0.1 --locate-threads 1 --owner "host$w" \
    2>"$work/worker$w.err" &
  pids+=($!)
done
sleep 1  # within the lease: nobody may have taken the crashed worker's jobs
held=$(psql "$pg" -qAtc "SELECT COUNT(*) FROM jobs WHERE lease_owner = 'crashed'")
[ "$held" = "$jobs" ] || { echo "jobs taken within the lease: $held of $jobs still held"; exit 1; }
for w in 0 1 2; do
  wait "${pids[$w]}" || { echo "worker $w failed"; cat "$work/worker$w.err"; exit 1; }
done
status_json=$(get "$reader" "$url/v1/sites/office/status")
grep -q '"pending_jobs":0' <<<"$status_json" || { echo "jobs left: $status_json"; exit 1; }
published=$(cat "$work"/worker?.err | grep -c 'published the map' || true)
[ "$published" -ge 1 ] || { echo "no worker published"; cat "$work"/worker?.err; exit 1; }

get "$reader" "$url/v1/sites/office/aps?format=csv" >"$work/served.csv"
"$apmap" locate "$work/survey.csv" -o "$work/locate.csv" >/dev/null 2>&1
cmp -s <(head -n 1 "$work/served.csv") <(head -n 1 "$work/locate.csv") ||
  { echo "served columns differ from apmap locate -o"; exit 1; }
# Every AP of `apmap locate` served within 1 cm (columns bssid, x_m, y_m by header name).
awk -F, '
  FNR == 1 { for (i = 1; i <= NF; i++) col[FILENAME, $i] = i; next }
  FILENAME == ARGV[1] { x[$col[FILENAME, "bssid"]] = $col[FILENAME, "x_m"];
                        y[$col[FILENAME, "bssid"]] = $col[FILENAME, "y_m"]; n1++; next }
  { b = $col[FILENAME, "bssid"]; n2++
    if (!(b in x)) { print "missing in served map: " b; bad = 1; next }
    dx = x[b] - $col[FILENAME, "x_m"]; dy = y[b] - $col[FILENAME, "y_m"]
    if (dx * dx + dy * dy > 1e-4) { print b ": served " x[b] "," y[b] " vs locate " $col[FILENAME, "x_m"] "," $col[FILENAME, "y_m"]; bad = 1 } }
  END { if (n1 != n2 || n1 < 6) { print "APs served " n1 ", located " n2; bad = 1 }
        if (!bad) printf "served map = apmap locate: %d APs within 1 cm (%d worker publishes)\n", n1, '"$published"'
        exit bad }' "$work/served.csv" "$work/locate.csv"
