#!/usr/bin/env bash
# Crash durability of `apmap serve` (issue 11): 4 clients post batches concurrently, the server
# is killed with SIGKILL in the middle, restarted on the same database; then every batch that
# was acknowledged (202) must be stored completely and exactly once, and every batch that was
# not acknowledged must be stored completely or not at all. Loopback only, bounded counts.
# Usage: crash_durability.sh APMAP_BINARY
set -euo pipefail
apmap=$1
work=$(mktemp -d)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill -9 "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
db=$work/apmap.db
admin=$("$apmap" keys add --db "$db" --name root --role admin 2>/dev/null)
phone=$("$apmap" keys add --db "$db" --name phone --role contributor 2>/dev/null)

start_server() {
  : >"$work/out"
  "$apmap" serve --db "$db" --listen 127.0.0.1:0 --rate 100000 --burst 100000 \
    --locate-threads 1 >"$work/out" 2>>"$work/err" &
  server_pid=$!
  for _ in $(seq 1 200); do
    if grep -q '^listening on http://' "$work/out"; then break; fi
    sleep 0.05
  done
  url=$(sed -n 's/^listening on //p' "$work/out")
  [ -n "$url" ] || { echo "server did not start"; cat "$work/err"; exit 1; }
}

start_server
curl -sf -o /dev/null -H "Authorization: Bearer $admin" -H 'Content-Type: application/json' \
  -d '{"id":"office","origin":{"lat":55.7105,"lon":13.21}}' "$url/v1/sites"

rows=50  # rows per batch; batch k's rows carry device "b<k>"
body() {
  local k=$1
  echo "t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device"
  for i in $(seq 1 $rows); do
    printf '%d,00:1a:1e:00:%02x:%02x,ssid,2412,-%d,%d.5,%d,0.5,,b%d\n' \
      "$i" $((k % 256)) $((i % 8)) $((40 + i % 40)) $((i % 30)) $((k % 20)) "$k"
  done
}

client() {  # client c posts batches c*1000+1 ... ; logs acknowledged ones
  local c=$1
  for j in $(seq 1 40); do
    local k=$((c * 1000 + j))
    body "$k" >"$work/body.$k"
    code=$(curl -s -o "$work/resp.$k" -w '%{http_code}' -H "Authorization: Bearer $phone" \
      -H 'Content-Type: text/csv' -H "Idempotency-Key: batch-$k" --data-binary @"$work/body.$k" \
      "$url/v1/sites/office/measurements" || true)
    if [ "$code" = 202 ]; then echo "$k" >>"$work/acked.$c"; fi
  done
}

for c in 1 2 3 4; do client "$c" & done
sleep 1.5
kill -9 "$server_pid"
wait "$server_pid" 2>/dev/null || true
server_pid=
wait  # the clients finish (their later requests fail: not acknowledged)
cat "$work"/acked.* 2>/dev/null | sort -n >"$work/acked" || true
acked=$(wc -l <"$work/acked")
[ "$acked" -gt 0 ] || { echo "no batch was acknowledged before the kill"; exit 1; }

start_server
curl -sf -H "Authorization: Bearer $admin" "$url/v1/sites/office/measurements" >"$work/rows.csv"
status=0
# Every acknowledged batch: all rows there, once; and a retry replays the same batch id.
while read -r k; do
  n=$(grep -c ",b$k\$" "$work/rows.csv" || true)
  if [ "$n" != "$rows" ]; then echo "acknowledged batch $k has $n rows, expected $rows"; status=1; fi
  first=$(sed -n 's/.*"batch":\([0-9]*\).*/\1/p' "$work/resp.$k")
  again=$(curl -s -H "Authorization: Bearer $phone" -H 'Content-Type: text/csv' \
    -H "Idempotency-Key: batch-$k" --data-binary @"$work/body.$k" \
    "$url/v1/sites/office/measurements" | sed -n 's/.*"batch":\([0-9]*\).*/\1/p')
  if [ "$first" != "$again" ]; then echo "batch $k: retry gave batch $again, first $first"; status=1; fi
done <"$work/acked"
# No batch is partial, whether acknowledged or not.
for f in "$work"/body.*; do
  k=${f##*.}
  n=$(grep -c ",b$k\$" "$work/rows.csv" || true)
  if [ "$n" != 0 ] && [ "$n" != "$rows" ]; then echo "batch $k is partial: $n rows"; status=1; fi
done
total=$(($(wc -l <"$work/rows.csv") - 1))
echo "$acked batches acknowledged before kill -9; $total rows stored after restart"
kill -TERM "$server_pid"
wait "$server_pid" || { echo "serve did not stop cleanly on SIGTERM"; status=1; }
server_pid=
exit $status
