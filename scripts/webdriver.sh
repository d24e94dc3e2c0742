# shellcheck shell=bash
# Headless Debian chromium through chromedriver's W3C WebDriver HTTP API, with curl and jq:
# sourced by tests/web/map_browser.sh (the web map's browser test) and scripts/map_screenshot.
# Loopback only; chromium runs with a new empty profile and every background network feature
# off (the machine's network may be closed). The caller defines fail() (message, exit 1) and
# calls wd_stop at exit.
#   wd_start WORKDIR             chromedriver on a free port and one session
#   wd METHOD PATH [JSON]        a WebDriver command → its JSON (fail() on a WebDriver error)
#   js 'return …;'               run a script in the page → the value as JSON
#   find_el CSS / click CSS / type_into CSS TEXT / wait_js 'return cond;' WHAT
#   screenshot FILE.png          the viewport as PNG
#   map_open URL KEY SITE        open URL/map/, enter the key and the site, wait until drawn
#   wd_stop                      end the session and chromedriver
WD_CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
WD_CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver}
wd_driver=
wd_driver_pid=
wd_session=

wd_available() { [ -x "$WD_CHROMIUM" ] && [ -x "$WD_CHROMEDRIVER" ]; }

wd_start() {
  local work=$1 port=
  "$WD_CHROMEDRIVER" --port=0 >"$work/chromedriver.out" 2>&1 &
  wd_driver_pid=$!
  for _ in $(seq 1 200); do
    port=$(sed -n 's/.*was started successfully on port \([0-9]*\).*/\1/p' "$work/chromedriver.out")
    [ -n "$port" ] && break
    sleep 0.05
  done
  [ -n "$port" ] || fail "chromedriver did not start: $(cat "$work/chromedriver.out")"
  wd_driver=http://127.0.0.1:$port
  mkdir -p "$work/chromium-profile"
  local caps
  caps=$(jq -nc --arg bin "$WD_CHROMIUM" --arg profile "$work/chromium-profile" '{capabilities:
    {alwaysMatch: {browserName: "chrome", "goog:chromeOptions": {binary: $bin, args: [
      "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--disable-dev-shm-usage", "--window-size=1280,900", ("--user-data-dir=" + $profile)]}}}}')
  wd_session=$(wd POST /session "$caps" | jq -r .value.sessionId)
  if [ -z "$wd_session" ] || [ "$wd_session" = null ]; then fail "no WebDriver session"; fi
  wd POST "/session/$wd_session/timeouts" '{"script": 30000, "pageLoad": 30000, "implicit": 5000}' \
    >/dev/null
}

wd_stop() {
  if [ -n "$wd_session" ] && [ -n "$wd_driver" ]; then
    curl -s -m 10 -X DELETE "$wd_driver/session/$wd_session" >/dev/null || true
  fi
  wd_session=
  if [ -n "$wd_driver_pid" ]; then
    kill "$wd_driver_pid" 2>/dev/null || true
    wait "$wd_driver_pid" 2>/dev/null || true
  fi
  wd_driver_pid=
}

wd() {
  local out
  out=$(curl -sS -m 60 -X "$1" -H 'Content-Type: application/json' ${3:+-d "$3"} "$wd_driver$2")
  if [ "$(jq -r '.value | type == "object" and has("error")' <<<"$out")" = true ]; then
    fail "WebDriver $1 $2: $(jq -c .value <<<"$out" | cut -c1-400)"
  fi
  printf '%s' "$out"
}
js() {
  wd POST "/session/$wd_session/execute/sync" "$(jq -nc --arg s "$1" '{script: $s, args: []}')" |
    jq -c .value
}
find_el() {
  wd POST "/session/$wd_session/element" \
    "$(jq -nc --arg s "$1" '{using: "css selector", value: $s}')" |
    jq -r '.value | to_entries[0].value'
}
wait_js() {  # polls ≤ 30 s
  for _ in $(seq 1 150); do
    [ "$(js "$1")" = true ] && return 0
    sleep 0.2
  done
  fail "timed out waiting for $2"
}
type_into() {
  local el
  el=$(find_el "$1")
  wd POST "/session/$wd_session/element/$el/clear" '{}' >/dev/null
  wd POST "/session/$wd_session/element/$el/value" "$(jq -nc --arg t "$2" '{text: $t}')" >/dev/null
}
click() { wd POST "/session/$wd_session/element/$(find_el "$1")/click" '{}' >/dev/null; }
screenshot() {
  wd GET "/session/$wd_session/screenshot" | jq -r .value | base64 -d >"$1"
  [ -s "$1" ] || fail "empty screenshot $1"
  echo "screenshot: $1"
}

map_open() {
  local url=$1 key=$2 site=$3
  wd POST "/session/$wd_session/url" "$(jq -nc --arg u "$url/map/" '{url: $u}')" >/dev/null
  # (Debian's libjs-leaflet 1.7.1~dfsg-7 says L.version "1.6.0": its build's version string.)
  wait_js 'return typeof L === "object" && typeof L.CRS.Simple === "object";' "Leaflet to load"
  type_into '#key' "$key"
  click '#key-save'
  wait_js 'return !document.getElementById("site-input").hidden ||
                  !document.getElementById("site-select").hidden;' "the site control"
  if [ "$(js 'return document.getElementById("site-select").hidden;')" = true ]; then
    type_into '#site-input' "$site"$'\uE007'  # Enter commits the typed site id
  else
    js "const s = document.getElementById('site-select'); s.value = $(jq -nc --arg s "$site" '$s');
        s.dispatchEvent(new Event('change')); return true;" >/dev/null
  fi
  wait_js 'return document.body.dataset.state === "ready";' "the site to load"
}
