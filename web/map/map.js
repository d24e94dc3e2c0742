// apmap web map (issue 11; docs/server.md "Web map").
//
// One site at a time, drawn in the site's local frame (thesis ch. 5: x east, y north, metres)
// with Leaflet's L.CRS.Simple, so that one map unit is one metre: a point (x_m, y_m) is the
// Leaflet LatLng (lat = y_m, lng = x_m), and an L.Circle's radius is in metres.
//
// What it reads (all through the server's JSON API, key in "Authorization: Bearer"):
//   GET /v1/sites                        the site list for the selector (if the server has it;
//                                        otherwise the site id is typed in)
//   GET /v1/sites/{site}/status          counts for the status line and the refresh poll
//   GET /v1/sites/{site}/aps             the AP map: markers, 95 % circles (r95_m), popups
//   GET /v1/sites/{site}/measurements    admin only (raw rows are personal data): the walks and
//                                        the measured-RSSI heatmap of a clicked AP
//   GET /map/sites/{site}/floors.json    optional floor images (static, see docs/server.md)
// Without the measurements (a reader key) a clicked AP shows its path-loss model's RSSI field,
// R(d) = C − 10 n log10(d) (thesis eq. 2.13) with the AP's fitted C and n, instead of the
// measured RSSI; the legend says which of the two is shown.
'use strict';

(function () {
  const KEY_STORAGE = 'apmap.key';
  const SITE_STORAGE = 'apmap.site';
  const RSSI_MIN_DBM = -95;  // colour ramp ends: the weakest and strongest RSSI a phone reports
  const RSSI_MAX_DBM = -35;  // in practice (thesis ch. 9 data lie between them)
  const MODEL_MIN_DISTANCE_M = 1;  // the path-loss model's reference distance (d0 = 1 m)
  const POLL_MS = 15000;
  // A pause longer than this between one device's scans starts a new walk: phones scan every
  // 1-5 s while walking (the simulated survey: 1.5 s), so a minute without a scan is a new walk.
  const WALK_GAP_S = 60;

  const state = {
    key: sessionStorage.getItem(KEY_STORAGE) || '',
    site: '',
    floor: 'all',  // 'all', 'none' (APs without a floor) or the floor number as a string
    aps: [],
    status: null,
    measurements: null,  // array of rows when the key may read them, else null
    floors: null,        // floors.json contents, or null
    selected: null,      // BSSID whose heatmap is shown
    fitted: '',          // site|floor the view was last fitted to
  };

  const map = L.map('map', {
    crs: L.CRS.Simple,
    minZoom: -6,
    maxZoom: 7,
    zoomSnap: 0.25,
    attributionControl: false,
  });
  map.setView([0, 0], 1);
  // Panes from bottom to top: floor image, heatmap, walks, 95 % circles, markers (overlayPane).
  [['floorPane', 210], ['heatPane', 350], ['walkPane', 360], ['r95Pane', 380]].forEach(
      ([name, z]) => { map.createPane(name).style.zIndex = String(z); });
  L.control.scale({metric: true, imperial: false}).addTo(map);

  const floorLayer = L.layerGroup().addTo(map);
  const heatLayer = L.layerGroup().addTo(map);
  const walkLayer = L.layerGroup().addTo(map);
  const r95Layer = L.layerGroup().addTo(map);
  const apLayer = L.layerGroup().addTo(map);
  L.control
      .layers(null, {
        'Floor image': floorLayer,
        'Heatmap of the clicked AP': heatLayer,
        'Walks (admin key)': walkLayer,
        '95 % circles': r95Layer,
        'APs': apLayer,
      })
      .addTo(map);

  const $ = (id) => document.getElementById(id);
  const latLng = (x_m, y_m) => L.latLng(y_m, x_m);
  const finite = (v) => typeof v === 'number' && Number.isFinite(v);
  const floorKey = (floor) => (floor === null || floor === undefined || floor === '' ?
                                   'none' : String(floor));
  const onFloor = (floor) => state.floor === 'all' || floorKey(floor) === state.floor;

  function setStatus(text, isError) {
    const el = $('status');
    el.textContent = text;
    el.classList.toggle('error', !!isError);
  }

  // GET a server path with the key; resolves to the Response (never rejects on HTTP errors).
  function api(path) {
    return fetch(path, {headers: {Authorization: 'Bearer ' + state.key}, cache: 'no-store'});
  }

  async function apiJson(path) {
    const res = await api(path);
    if (!res.ok) {
      let message = res.status + ' ' + res.statusText;
      try {
        const body = await res.json();
        if (body && typeof body.error === 'string') message += ': ' + body.error;
      } catch (e) { /* not JSON: the status line says enough */ }
      const err = new Error(path + ': ' + message);
      err.status = res.status;
      throw err;
    }
    return res.json();
  }

  // The measurement CSV of docs/formats.md (header t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,
  // e_m,floor,device). Quoted fields (SSIDs with commas) are handled; a row that does not parse
  // is skipped, since the map only draws what it can.
  function parseMeasurementCsv(text) {
    const lines = text.split(/\r?\n/);
    const header = splitCsvLine(lines[0] || '');
    const col = {};
    header.forEach((name, i) => { col[name] = i; });
    const need = ['t_s', 'bssid', 'rssi_dbm', 'x_m', 'y_m'];
    if (!need.every((name) => name in col)) return [];
    const rows = [];
    for (let i = 1; i < lines.length; ++i) {
      if (lines[i] === '') continue;
      const f = splitCsvLine(lines[i]);
      const row = {
        t_s: Number(f[col.t_s]),
        bssid: (f[col.bssid] || '').toLowerCase(),
        rssi_dbm: Number(f[col.rssi_dbm]),
        x_m: Number(f[col.x_m]),
        y_m: Number(f[col.y_m]),
        floor: 'floor' in col && f[col.floor] !== '' ? Number(f[col.floor]) : null,
        device: 'device' in col ? f[col.device] || '' : '',
      };
      if ([row.t_s, row.rssi_dbm, row.x_m, row.y_m].every(Number.isFinite)) rows.push(row);
    }
    return rows;
  }

  function splitCsvLine(line) {
    const out = [];
    let field = '', quoted = false;
    for (let i = 0; i < line.length; ++i) {
      const c = line[i];
      if (quoted) {
        if (c === '"' && line[i + 1] === '"') {
          field += '"';
          ++i;
        } else if (c === '"') {
          quoted = false;
        } else {
          field += c;
        }
      } else if (c === '"') {
        quoted = true;
      } else if (c === ',') {
        out.push(field);
        field = '';
      } else {
        field += c;
      }
    }
    out.push(field);
    return out;
  }

  // Colour ramp blue → cyan → green → yellow → red over [RSSI_MIN_DBM, RSSI_MAX_DBM].
  const RAMP = [[0x2b, 0x3c, 0xc9], [0x1f, 0xb5, 0xc9], [0x4c, 0xc9, 0x4c], [0xf2, 0xd3, 0x1b],
                [0xe8, 0x37, 0x1b]];
  function rampRgb(rssi_dbm) {
    let t = (rssi_dbm - RSSI_MIN_DBM) / (RSSI_MAX_DBM - RSSI_MIN_DBM);
    t = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
    const i = Math.min(RAMP.length - 2, Math.floor(t));
    const u = t - i;
    return RAMP[i].map((a, k) => Math.round(a + u * (RAMP[i + 1][k] - a)));
  }
  const rampCss = (rssi_dbm) => 'rgb(' + rampRgb(rssi_dbm).join(',') + ')';

  // --- the site list and the floor selector --------------------------------------------------

  async function loadSites() {
    const select = $('site-select');
    const input = $('site-input');
    let ids = [];
    try {
      const doc = await apiJson('/v1/sites');
      const list = Array.isArray(doc) ? doc : doc.sites;
      if (Array.isArray(list)) ids = list.map((s) => (typeof s === 'string' ? s : s.id));
    } catch (e) {
      ids = [];  // no site list route (or the key may not use it): the id is typed in
    }
    const wanted = new URLSearchParams(location.hash.slice(1)).get('site') ||
        sessionStorage.getItem(SITE_STORAGE) || input.value || '';
    if (ids.length > 0) {
      select.replaceChildren(...ids.map((id) => new Option(id, id)));
      select.value = ids.includes(wanted) ? wanted : ids[0];
      select.hidden = false;
      input.hidden = true;
      return select.value;
    }
    select.hidden = true;
    input.hidden = false;
    input.value = wanted;
    return wanted;
  }

  function fillFloors() {
    const keys = new Set();
    state.aps.forEach((ap) => keys.add(floorKey(ap.floor)));
    (state.measurements || []).forEach((m) => keys.add(floorKey(m.floor)));
    ((state.floors && state.floors.floors) || []).forEach((f) => keys.add(floorKey(f.floor)));
    const sorted = [...keys].sort((a, b) => {
      if (a === 'none' || b === 'none') return a === 'none' ? 1 : -1;
      return Number(a) - Number(b);
    });
    const select = $('floor-select');
    const options = [new Option('all', 'all')].concat(
        sorted.map((k) => new Option(k === 'none' ? 'no floor' : k, k)));
    select.replaceChildren(...options);
    if (!sorted.includes(state.floor)) state.floor = 'all';
    select.value = state.floor;
  }

  // --- loading and drawing one site ----------------------------------------------------------

  async function loadSite() {
    if (!state.key) return setStatus('enter an API key (reader or admin)', true);
    if (!state.site) return setStatus('enter a site id', true);
    sessionStorage.setItem(SITE_STORAGE, state.site);
    document.body.dataset.state = 'loading';
    setStatus('loading ' + state.site + ' …');
    const base = '/v1/sites/' + encodeURIComponent(state.site);
    try {
      const [status, aps] = await Promise.all([apiJson(base + '/status'), apiJson(base + '/aps')]);
      state.status = status;
      state.aps = Array.isArray(aps.aps) ? aps.aps : [];
    } catch (e) {
      document.body.dataset.state = 'error';
      state.aps = [];
      render();
      return setStatus(e.message, true);
    }
    // Optional parts: a reader key gets 403 for the measurements, a site without floor images
    // 404 for floors.json; neither is an error of the page.
    const [measurements, floors] = await Promise.all([
      api(base + '/measurements')
          .then((res) => (res.ok ? res.text().then(parseMeasurementCsv) : null))
          .catch(() => null),
      fetch('sites/' + encodeURIComponent(state.site) + '/floors.json', {cache: 'no-store'})
          .then((res) => (res.ok ? res.json() : null))
          .catch(() => null),
    ]);
    state.measurements = measurements;
    state.floors = floors && Array.isArray(floors.floors) ? floors : null;
    fillFloors();
    render();
    document.body.dataset.state = 'ready';
  }

  function located(ap) { return finite(ap.x_m) && finite(ap.y_m); }

  function render() {
    [floorLayer, heatLayer, walkLayer, r95Layer, apLayer].forEach((l) => l.clearLayers());
    const bounds = L.latLngBounds([]);
    drawFloorImage(bounds);
    let shown = 0;
    for (const ap of state.aps) {
      if (!located(ap) || !onFloor(ap.floor)) continue;
      const p = latLng(ap.x_m, ap.y_m);
      bounds.extend(p);
      if (finite(ap.r95_m) && ap.r95_m > 0) {
        const circle = L.circle(p, {
          radius: ap.r95_m,
          pane: 'r95Pane',
          interactive: false,
          className: 'ap-r95',
          color: '#3465a4',
          weight: 1,
          fillOpacity: 0.08,
        }).addTo(r95Layer);
        bounds.extend(circle.getBounds());
      }
      const flagged = typeof ap.flags === 'string' && ap.flags !== '';
      const marker = L.circleMarker(p, {
        radius: 7,
        className: 'ap-marker',
        color: '#fff',
        weight: 2,
        fillColor: flagged ? '#c4302b' : '#204a87',
        fillOpacity: 0.95,
        bubblingMouseEvents: false,  // a marker click must not reach the map (clears the heat)
      });
      marker.bindPopup(() => popupContent(ap));
      marker.on('click', () => showHeat(ap));
      marker.addTo(apLayer);
      const el = marker.getElement();
      if (el) el.setAttribute('data-bssid', ap.bssid);
      ++shown;
    }
    drawWalks(bounds);
    if (state.selected) {
      const ap = state.aps.find((a) => a.bssid === state.selected && onFloor(a.floor));
      if (ap) showHeat(ap); else state.selected = null;
    }
    if (!state.selected) {
      $('legend').hidden = true;
      delete document.body.dataset.heat;
    }
    const fitKey = state.site + '|' + state.floor;
    if (bounds.isValid() && state.fitted !== fitKey) {
      map.fitBounds(bounds.pad(0.05));
      state.fitted = fitKey;
    }
    const total = state.aps.filter(located).length;
    document.body.dataset.apsShown = String(shown);
    document.body.dataset.apsLocated = String(total);
    const s = state.status || {};
    const parts = [shown + ' of ' + total + ' located APs shown'];
    if (finite(s.measurements)) parts.push(s.measurements + ' measurements');
    if (finite(s.pending_jobs)) parts.push(s.pending_jobs + ' pending jobs');
    if (!state.measurements) parts.push('walks need an admin key');
    setStatus(state.site + ': ' + parts.join(' · '));
  }

  function drawFloorImage(bounds) {
    const entries = (state.floors && state.floors.floors) || [];
    const entry = entries.find((f) => floorKey(f.floor) === state.floor) ||
        (state.floor === 'all' && entries.length === 1 ? entries[0] : null);
    if (!entry || typeof entry.image !== 'string' || !Array.isArray(entry.bounds_m)) return;
    const [[x0, y0], [x1, y1]] = entry.bounds_m;
    if (![x0, y0, x1, y1].every(finite)) return;
    // A relative image path is relative to the site's folder; no other origins (CSP: 'self').
    const url = new URL(entry.image, new URL('sites/' + encodeURIComponent(state.site) + '/',
                                             location.href));
    const b = L.latLngBounds(latLng(x0, y0), latLng(x1, y1));
    L.imageOverlay(url.href, b, {pane: 'floorPane', className: 'floor-image', opacity: 0.9})
        .addTo(floorLayer);
    bounds.extend(b);
  }

  // Walks: each device's measurement positions in time order (one phone's walk on this floor).
  // The measurement rows carry the device, not the batch, so a device's batches join up.
  function drawWalks(bounds) {
    if (!state.measurements) return;
    const byDevice = new Map();
    for (const m of state.measurements) {
      if (!onFloor(m.floor)) continue;
      const key = (m.device || '(no device)') + (state.floor === 'all' ? '|' + floorKey(m.floor) : '');
      if (!byDevice.has(key)) byDevice.set(key, []);
      byDevice.get(key).push(m);
    }
    let hue = 20;
    for (const [key, rows] of byDevice) {
      rows.sort((a, b) => a.t_s - b.t_s);
      const segments = [];  // a new walk after a pause in the scans
      let points = 0;
      let last = null;
      for (const r of rows) {
        if (last && last.t_s === r.t_s && last.x_m === r.x_m && last.y_m === r.y_m) continue;
        if (!last || r.t_s - last.t_s > WALK_GAP_S) segments.push([]);
        segments[segments.length - 1].push(latLng(r.x_m, r.y_m));
        ++points;
        last = r;
      }
      const line = L.polyline(segments, {
        pane: 'walkPane',
        className: 'walk',
        color: 'hsl(' + hue + ',70%,40%)',
        weight: 2,
        opacity: 0.7,
      }).addTo(walkLayer);
      line.bindTooltip(key.split('|')[0] + ': ' + segments.length + ' walks, ' + points +
                           ' scan positions', {sticky: true});
      bounds.extend(line.getBounds());
      hue = (hue + 67) % 360;
    }
  }

  function popupContent(ap) {
    const div = document.createElement('div');
    div.className = 'ap-popup';
    const table = document.createElement('table');
    const fmt = (v, digits, unit) => (finite(v) ? v.toFixed(digits) + (unit || '') : '—');
    const rows = [
      ['BSSID', ap.bssid],
      ['SSID', ap.ssid || '(hidden)'],
      ['method', ap.method],
      ['n_meas', String(ap.n_meas)],
      ['flags', ap.flags || '—'],
      ['floor', ap.floor === null || ap.floor === undefined ? '—' : String(ap.floor)],
      ['x, y', fmt(ap.x_m, 2) + ', ' + fmt(ap.y_m, 2) + ' m'],
      ['r95', fmt(ap.r95_m, 2, ' m')],
      ['C, n', fmt(ap.c_dbm, 1, ' dBm') + ', ' + fmt(ap.n, 2)],
    ];
    for (const [name, value] of rows) {
      const tr = table.insertRow();
      const th = document.createElement('th');
      th.textContent = name;  // textContent: SSIDs are user data, never HTML
      tr.appendChild(th);
      tr.insertCell().textContent = value;
    }
    div.appendChild(table);
    return div;
  }

  // --- the heatmap of one AP -------------------------------------------------------------------

  function showHeat(ap) {
    heatLayer.clearLayers();
    state.selected = ap.bssid;
    const legend = $('legend');
    const rows = (state.measurements || [])
                     .filter((m) => m.bssid === ap.bssid && floorKey(m.floor) === floorKey(ap.floor));
    if (rows.length > 0) {
      for (const m of rows) {
        L.circleMarker(latLng(m.x_m, m.y_m), {
          pane: 'heatPane',
          className: 'heat-point',
          radius: 4,
          stroke: false,
          fillColor: rampCss(m.rssi_dbm),
          fillOpacity: 0.85,
          interactive: false,
        }).addTo(heatLayer);
      }
      showLegend('measured RSSI of ' + ap.bssid + ' (' + rows.length + ' readings)');
    } else if (finite(ap.c_dbm) && finite(ap.n)) {
      drawModelField(ap);
      showLegend('model RSSI of ' + ap.bssid + ': C − 10 n log10 d, C = ' + ap.c_dbm.toFixed(1) +
                 ' dBm, n = ' + ap.n.toFixed(2));
    } else {
      legend.hidden = true;
    }
    document.body.dataset.heat = rows.length > 0 ? 'measured' : (legend.hidden ? 'none' : 'model');
  }

  // The fitted path-loss model over a square around the AP: a canvas image overlay.
  function drawModelField(ap) {
    const half_m = Math.max(20, 3 * (finite(ap.r95_m) ? ap.r95_m : 0));
    const n_px = 160;
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = n_px;
    const ctx = canvas.getContext('2d');
    const img = ctx.createImageData(n_px, n_px);
    for (let row = 0; row < n_px; ++row) {
      for (let col = 0; col < n_px; ++col) {
        const dx = ((col + 0.5) / n_px * 2 - 1) * half_m;
        const dy = (1 - (row + 0.5) / n_px * 2) * half_m;  // canvas rows go down, y goes up
        const d_m = Math.max(MODEL_MIN_DISTANCE_M, Math.hypot(dx, dy));
        const rgb = rampRgb(ap.c_dbm - 10 * ap.n * Math.log10(d_m));
        const i = 4 * (row * n_px + col);
        img.data[i] = rgb[0];
        img.data[i + 1] = rgb[1];
        img.data[i + 2] = rgb[2];
        img.data[i + 3] = 140;
      }
    }
    ctx.putImageData(img, 0, 0);
    const b = L.latLngBounds(latLng(ap.x_m - half_m, ap.y_m - half_m),
                             latLng(ap.x_m + half_m, ap.y_m + half_m));
    L.imageOverlay(canvas.toDataURL('image/png'), b, {
      pane: 'heatPane',
      className: 'heat-model',
      interactive: false,
    }).addTo(heatLayer);
  }

  function showLegend(title) {
    const legend = $('legend');
    const t = document.createElement('div');
    t.textContent = title;
    const ramp = document.createElement('div');
    ramp.className = 'ramp';
    const ends = document.createElement('div');
    ends.className = 'ends';
    ends.append(Object.assign(document.createElement('span'), {textContent: RSSI_MIN_DBM + ' dBm'}),
                Object.assign(document.createElement('span'), {textContent: RSSI_MAX_DBM + ' dBm'}));
    legend.replaceChildren(t, ramp, ends);
    legend.hidden = false;
  }

  // --- controls --------------------------------------------------------------------------------

  async function start() {
    $('key').value = state.key;
    if (!state.key) return setStatus('enter an API key (reader or admin)', true);
    state.site = await loadSites();
    state.fitted = '';
    await loadSite();
  }

  $('key-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    state.key = $('key').value.trim();
    sessionStorage.setItem(KEY_STORAGE, state.key);
    start();
  });
  $('key-forget').addEventListener('click', () => {
    sessionStorage.removeItem(KEY_STORAGE);
    state.key = '';
    $('key').value = '';
    setStatus('key forgotten', false);
  });
  $('site-select').addEventListener('change', (ev) => {
    state.site = ev.target.value;
    state.selected = null;
    loadSite();
  });
  $('site-input').addEventListener('change', (ev) => {
    state.site = ev.target.value.trim();
    state.selected = null;
    loadSite();
  });
  $('floor-select').addEventListener('change', (ev) => {
    state.floor = ev.target.value;
    render();
  });
  $('reload').addEventListener('click', () => loadSite());
  map.on('click', () => {  // a click on the empty map clears the heatmap
    heatLayer.clearLayers();
    state.selected = null;
    $('legend').hidden = true;
  });

  // Keep the map current: reload when the site's counts change (a new batch, a finished job).
  setInterval(async () => {
    if (!state.key || !state.site || document.hidden) return;
    try {
      const s = await apiJson('/v1/sites/' + encodeURIComponent(state.site) + '/status');
      const old = state.status || {};
      if (s.aps !== old.aps || s.measurements !== old.measurements ||
          s.pending_jobs !== old.pending_jobs) {
        await loadSite();
      }
    } catch (e) { /* the next poll tries again; the status line keeps the last state */ }
  }, POLL_MS);

  start();
})();
