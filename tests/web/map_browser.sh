#!/usr/bin/env bash
# The web map in a real browser (issue 11, docs/server.md "Web map"): `apmap serve` on a temp
# database and a free loopback port, a site, the simulated office survey (thesis §10.2, 6 APs)
# submitted by two phones on floor 0 and a copy of three of its APs (other BSSIDs) on floor 1,
# the floor images of the site; once the map is computed, headless Debian chromium driven
# through chromedriver's W3C WebDriver HTTP API (curl) opens /map/, takes the admin key typed
# into the page and checks: one marker per located AP, a marker's popup shows its BSSID and
# method, its heatmap is drawn, the floor selector changes the markers and the floor image,
# a reader key gets the model heatmap and no walks. Screenshots go to the output folder.
# Exit 77 (skipped) only when chromium or chromedriver is absent. Loopback only, bounded waits.
# Usage: map_browser.sh APMAP_BINARY WEB_ROOT LEAFLET_DIR [OUTPUT_DIR]
set -euo pipefail
apmap=$1
web_root=$2
leaflet_dir=$3
out_dir=${4:-$PWD}
# shellcheck source-path=SCRIPTDIR source=../../scripts/webdriver.sh
source "$(dirname "$0")/../../scripts/webdriver.sh"
if ! wd_available; then
  echo "SKIP: $WD_CHROMIUM or $WD_CHROMEDRIVER is not installed (Debian chromium, chromium-driver)"
  exit 77
fi
for tool in curl jq base64; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is needed (scripts/bootstrap)"; exit 1; }
done
if [ ! -f "$leaflet_dir/leaflet.js" ]; then
  echo "FAIL: no leaflet.js in $leaflet_dir (Debian package libjs-leaflet; APMAP_LEAFLET_DIR)"
  exit 1
fi

work=$(mktemp -d)
server_pid=
cleanup() {
  wd_stop
  if [ -n "$server_pid" ]; then
    kill "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {  # to stderr: it may run inside $(…)
  echo "FAIL: $*" >&2
  if [ -f "$work/serve.err" ]; then
    echo "--- apmap serve stderr" >&2
    tail -20 "$work/serve.err" >&2
  fi
  exit 1
}

# --- the server, its keys, the site, the measurements --------------------------------------
db=$work/apmap.db
admin=$("$apmap" keys add --db "$db" --name root --role admin 2>/dev/null)
phone=$("$apmap" keys add --db "$db" --name phone --role contributor 2>/dev/null)
reader=$("$apmap" keys add --db "$db" --name viewer --role reader 2>/dev/null)

# Floor images: an SVG per floor (a grid every 10 m of the local frame, so the screenshot shows
# the frame) over the survey's office (its walks span x 85 … 141 m, y 53 … 93 m), and the
# floors.json that places them (bounds_m: [[x_min, y_min], [x_max, y_max]] in the local frame).
x0=80 y0=45 x1=150 y1=100
mkdir -p "$work/floors/office"
for f in 0 1; do
  {
    w=$((x1 - x0)) h=$((y1 - y0))
    echo "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"$((10 * w))\" height=\"$((10 * h))\" viewBox=\"0 0 $w $h\">"
    echo "<rect width=\"$w\" height=\"$h\" fill=\"$([ $f = 0 ] && echo '#fff4dc' || echo '#dcefff')\"/>"
    for x in $(seq 0 10 "$w"); do
      echo "<line x1=\"$x\" y1=\"0\" x2=\"$x\" y2=\"$h\" stroke=\"#999\" stroke-width=\"0.15\"/>"
    done
    for y in $(seq 0 10 "$h"); do  # SVG y points down: local y = y1 − SVG y
      echo "<line x1=\"0\" y1=\"$y\" x2=\"$w\" y2=\"$y\" stroke=\"#999\" stroke-width=\"0.15\"/>"
    done
    echo "<text x=\"1\" y=\"4\" font-size=\"3\">floor $f (test image)</text></svg>"
  } >"$work/floors/office/floor$f.svg"
done
cat >"$work/floors/office/floors.json" <<JSON
{"floors": [{"floor": 0, "image": "floor0.svg", "bounds_m": [[$x0, $y0], [$x1, $y1]]},
            {"floor": 1, "image": "floor1.svg", "bounds_m": [[$x0, $y0], [$x1, $y1]]}]}
JSON

"$apmap" serve --db "$db" --listen 127.0.0.1:0 --locate-threads 2 --web-root "$web_root" \
  --leaflet-dir "$leaflet_dir" --floor-dir "$work/floors" >"$work/serve.out" 2>"$work/serve.err" &
server_pid=$!
url=
for _ in $(seq 1 200); do
  url=$(sed -n 's/^listening on //p' "$work/serve.out")
  [ -n "$url" ] && break
  kill -0 "$server_pid" 2>/dev/null || fail "apmap serve exited"
  sleep 0.05
done
[ -n "$url" ] || fail "apmap serve did not print 'listening on' within 10 s"
case $url in http://127.0.0.1:*) ;; *) fail "not a loopback URL: $url" ;; esac

api() { curl -sS -m 30 -H "Authorization: Bearer $1" "${@:2}"; }
code=$(api "$admin" -o /dev/null -w '%{http_code}' -H 'Content-Type: application/json' \
  -d '{"id":"office","origin":{"lat":55.7105,"lon":13.21},"rotation_deg":0}' "$url/v1/sites")
[ "$code" = 201 ] || fail "POST /v1/sites: $code"

"$apmap" simulate survey --seed 2011 -o "$work/survey.csv" --truth "$work/truth.csv" >/dev/null
# floor 0: the survey; floor 1: its APs 1-3 as other BSSIDs (…:20:0k), another phone.
awk -F, -v OFS=, 'NR == 1 { print; next } { $9 = 0; print }' "$work/survey.csv" >"$work/floor0.csv"
awk -F, -v OFS=, 'NR == 1 { print; next }
  $2 ~ /:10:0[123]$/ { sub(/:10:/, ":20:", $2); $9 = 1; $10 = "phone-upstairs"; print }' \
  "$work/survey.csv" >"$work/floor1.csv"
for f in floor0 floor1; do
  code=$(api "$phone" -o "$work/$f.resp" -w '%{http_code}' -H 'Content-Type: text/csv' \
    --data-binary @"$work/$f.csv" "$url/v1/sites/office/measurements")
  [ "$code" = 202 ] || fail "POST measurements ($f): $code $(cat "$work/$f.resp")"
  [ "$(jq .rejected "$work/$f.resp")" = 0 ] || fail "$f: rows rejected: $(cat "$work/$f.resp")"
done

# Wait (≤ 180 s) for the worker: no pending jobs and APs in the map.
for _ in $(seq 1 360); do
  api "$reader" "$url/v1/sites/office/status" >"$work/status.json" || true
  if [ "$(jq -r '.pending_jobs == 0 and .aps > 0' "$work/status.json" 2>/dev/null)" = true ]; then
    break
  fi
  sleep 0.5
done
[ "$(jq -r '.pending_jobs == 0 and .aps > 0' "$work/status.json")" = true ] ||
  fail "map not computed within 180 s: $(cat "$work/status.json")"
api "$reader" "$url/v1/sites/office/aps" >"$work/aps.json"
located=$(jq '[.aps[] | select(.x_m != null and .y_m != null)] | length' "$work/aps.json")
located1=$(jq '[.aps[] | select(.x_m != null and .y_m != null and .floor == 1)] | length' \
  "$work/aps.json")
# the AP to click: a floor-0 one without a floor-1 twin at the same place (APs 4-6)
bssid=$(jq -r '[.aps[] | select(.x_m != null and .floor == 0 and (.bssid | test(":10:0[456]$")))][0].bssid' \
  "$work/aps.json")
method=$(jq -r "[.aps[] | select(.bssid == \"$bssid\" and .floor == 0)][0].method" "$work/aps.json")
echo "map: $located located APs ($located1 on floor 1); clicking $bssid ($method)"
# the survey's 6 APs are all located (`apmap simulate survey`: "6 estimated, 0 missing"), so are
# their 3 floor-1 copies
if [ "$located" != 9 ] || [ "$located1" != 3 ]; then
  fail "expected 9 located APs, 3 on floor 1: $(cat "$work/aps.json")"
fi

# The static routes themselves: types, cache headers, traversal refused.
head_of() { curl -sS -m 10 -o /dev/null -D - "$url$1" | tr -d '\r'; }
head_of /map/ | grep -qi '^content-type: text/html' || fail "/map/ is not text/html"
head_of /map/leaflet/leaflet.js | grep -qi '^cache-control: public, max-age' ||
  fail "/map/leaflet/leaflet.js: no cache header"
for bad in '/map/../CMakeLists.txt' '/map/%2e%2e/%2e%2e/etc/passwd' '/map/leaflet/..%2f..%2fpasswd'; do
  c=$(curl -sS -m 10 --path-as-is -o /dev/null -w '%{http_code}' "$url$bad")
  [ "$c" = 404 ] || [ "$c" = 400 ] || fail "$bad answered $c"
done

# --- the browser ---------------------------------------------------------------------------
wd_start "$work"
map_open "$url" "$admin" office
echo "Leaflet $(js 'return L.version;')"

markers=$(js 'return document.querySelectorAll("path.ap-marker").length;')
circles=$(js 'return document.querySelectorAll("path.ap-r95").length;')
echo "all floors: $markers markers, $circles 95 % circles (located APs: $located)"
[ "$markers" = "$located" ] || fail "$markers AP markers, $located located APs"
[ "$circles" = "$located" ] || fail "$circles 95 % circles, $located located APs"
walks=$(js 'return document.querySelectorAll("path.walk").length;')
[ "$walks" -ge 3 ] || fail "$walks walks drawn with an admin key (3 devices × floors expected)"

click "path.ap-marker[data-bssid=\"$bssid\"]"
wait_js 'return !!document.querySelector(".leaflet-popup-content");' "the popup"
popup=$(js 'return document.querySelector(".leaflet-popup-content").textContent;' | jq -r .)
echo "popup: $popup"
grep -qF "$bssid" <<<"$popup" || fail "popup lacks the BSSID $bssid"
grep -qF "$method" <<<"$popup" || fail "popup lacks the method $method"
grep -q 'n_meas' <<<"$popup" || fail "popup lacks n_meas"
[ "$(js 'return document.body.dataset.heat;' | jq -r .)" = measured ] ||
  fail "no measured heatmap for an admin key"
heat=$(js 'return document.querySelectorAll("path.heat-point").length;')
expected_heat=$(awk -F, -v b="$bssid" '$2 == b' "$work/floor0.csv" | wc -l)
echo "heatmap: $heat measured points ($expected_heat rows of $bssid)"
[ "$heat" = "$expected_heat" ] || fail "$heat heat points, $expected_heat measurements"
image_all=$(js 'const i = document.querySelector("img.floor-image"); return i ? i.src : "";' | jq -r .)
mkdir -p "$out_dir"
screenshot "$out_dir/web_map.png"

# The floor selector: floor 1 shows its own APs and image only.
click '#floor-select option[value="1"]'
wait_js "return document.querySelectorAll('path.ap-marker').length === $located1;" \
  "the floor-1 markers ($located1)"
image1=$(js 'const i = document.querySelector("img.floor-image"); return i ? i.src : "";' | jq -r .)
case $image1 in */sites/office/floor1.svg) ;; *) fail "floor 1 image: '$image1'" ;; esac
[ "$(js 'const i = document.querySelector("img.floor-image"); return i.complete && i.naturalWidth > 0;')" = true ] ||
  fail "floor 1 image did not load"
[ "$(js 'return document.getElementById("legend").hidden && !document.body.dataset.heat;')" = true ] ||
  fail "the floor-0 AP's heatmap legend is still shown on floor 1"
echo "floor 1: $located1 markers, image $image1 (all floors: ${image_all:-none})"
screenshot "$out_dir/web_map_floor1.png"

# A reader key: the same markers, no walks (raw rows are admin-only), the model heatmap.
click '#key-forget'
type_into '#key' "$reader"
click '#key-save'
wait_js 'return document.body.dataset.state === "ready" && document.body.dataset.apsShown === "'"$located1"'";' \
  "the reader's map"
[ "$(js 'return document.querySelectorAll("path.walk").length;')" = 0 ] ||
  fail "walks drawn for a reader key"
bssid1=$(jq -r '[.aps[] | select(.x_m != null and .floor == 1)][0].bssid' "$work/aps.json")
click "path.ap-marker[data-bssid=\"$bssid1\"]"
wait_js 'return document.body.dataset.heat === "model" && !!document.querySelector("img.heat-model");' \
  "the model heatmap for a reader key"
screenshot "$out_dir/web_map_reader.png"
echo "PASS: web map in headless chromium"
