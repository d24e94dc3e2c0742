#!/usr/bin/env bash
# keys_cycle.sh APMAP: `apmap keys add`, `keys list`, `keys revoke` on one fresh database: the
# list shows both keys valid, then the revoked one with its revocation time and the other still
# valid; revoking it again keeps the first time.
set -euo pipefail
apmap=$1
db=$(mktemp -d)/keys.db
trap 'rm -rf "$(dirname "$db")"' EXIT
"$apmap" keys add --db "$db" --name ops --role admin >/dev/null 2>&1
"$apmap" keys add --db "$db" --name phone-1 --role contributor >/dev/null 2>&1
list=$("$apmap" keys list --db "$db")
echo "$list"
[ "$(echo "$list" | awk -F'\t' 'NR > 1 && $5 == "-"' | wc -l)" -eq 2 ] || { echo "FAIL: 2 valid keys expected"; exit 1; }
"$apmap" keys revoke --db "$db" 2 2>&1 | grep -q "revoked" || { echo "FAIL: revoke said nothing"; exit 1; }
list=$("$apmap" keys list --db "$db")
echo "$list"
revoked=$(echo "$list" | awk -F'\t' '$1 == 2 { print $5 }')
[[ "$revoked" =~ ^[0-9]+$ ]] || { echo "FAIL: key 2 not revoked: $revoked"; exit 1; }
[ "$(echo "$list" | awk -F'\t' '$1 == 1 { print $5 }')" = "-" ] || { echo "FAIL: key 1 revoked"; exit 1; }
"$apmap" keys revoke --db "$db" 2 2>/dev/null
json=$("$apmap" keys list --db "$db" --json)
echo "$json" | grep -q '"revoked_s": null' || { echo "FAIL: key 1 in JSON"; exit 1; }
[ "$(echo "$json" | grep -c '"revoked_s": [0-9]')" -eq 1 ] || { echo "FAIL: JSON revocations"; exit 1; }
echo "PASS"
