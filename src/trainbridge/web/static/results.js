// trainbridge web app: results of a run or a check, read at a glance; the time history;
// runs compared. Displacements in mm and accelerations in m/s² on the page (the CSV
// downloads keep the SI units of `trainbridge run --json`).
"use strict";

// deck acceleration limits [m/s²] per track form, from /api/limits (EN 1990 A2.4.4.2.1(4)P)
let LIMITS = [];
const LIMIT_COLORS = ["#c00", "#e80", "#a0a"];
const TRACK_WORDS = { "ballasted": "ballasted track", "direct-fastening": "direct fastening" };
function setLimits(byTrack) {
  LIMITS = Object.entries(byTrack).map(([k, lim]) => [lim, `limit ${lim} m/s² (${TRACK_WORDS[k] || k})`, k]);
}
const PAGE_ROWS = 50;
const fmt = (x, n = 4) => (typeof x === "number" ? Number(x.toPrecision(n)).toString() : (x === null || x === undefined ? "" : String(x)));

// colours: ten well separated ones, beyond that hues spread evenly at two lightnesses
const TEN = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
function seriesColors(n) {
  if (n <= TEN.length) return TEN.slice(0, n);
  return Array.from({ length: n }, (_, i) => `hsl(${Math.round((i * 360) / n)}, 70%, ${i % 2 ? 32 : 52}%)`);
}

// the columns of the result rows: header with its unit, the value as shown
const COLUMNS = {
  train: ["train", (v) => v],
  speed_kmh: ["speed [km/h]", (v) => fmt(v, 6)],
  max_displacement: ["max |w| [mm]", (v) => fmt(1e3 * v, 4)],
  max_acceleration: ["max |a| [m/s²]", (v) => fmt(v, 4)],
  min_contact_force_ratio: ["min F/P [-]", (v) => fmt(v, 4)],
  max_contact_force_ratio: ["max F/P [-]", (v) => fmt(v, 4)],
  min_contact_force_axle: ["axle of min F/P [-]", (v) => fmt(v)],
  min_contact_force_ratio_filtered: ["min F/P filtered [-]", (v) => fmt(v, 4)],
  lift_off_duration: ["lift-off [s]", (v) => fmt(v, 4)],
  max_twist: ["max twist [mm/3 m]", (v) => fmt(1e3 * v, 4)],
  max_carbody_acceleration: ["max car-body |a| [m/s²]", (v) => fmt(v, 4)],
  max_displacement_position: ["point of max |w| [x/L]", (v) => fmt(v, 4)],
  max_acceleration_position: ["point of max |a| [x/L]", (v) => fmt(v, 4)],
  max_bending_moment: ["max M [kN m]", (v) => fmt(1e-3 * v, 5)],
  min_bending_moment: ["min M [kN m]", (v) => fmt(1e-3 * v, 5)],
  max_shear_force: ["max |V| [kN]", (v) => fmt(1e-3 * v, 5)],
  position_of_max_acceleration: ["point of max |a| [x/L]", (v) => fmt(v, 4)],
};
// row keys that repeat another column under a second name (kept in downloads, not shown twice)
const SAME_AS = { position_of_max_acceleration: "max_acceleration_position" };
function column(key) { return COLUMNS[key] || [key, (v) => fmt(v, 6)]; }

function byTrain(rows) {
  const m = new Map();
  for (const r of rows) { if (!m.has(r.train)) m.set(r.train, []); m.get(r.train).push(r); }
  return m;
}
function governing(rows, key) { return rows.reduce((g, r) => (r[key] > g[key] ? r : g), rows[0]); }
function envelope(rows, key, scale) {
  const speeds = [...new Set(rows.map((r) => r.speed_kmh))].sort((a, b) => a - b);
  return { x: speeds, y: speeds.map((v) => Math.max(...rows.filter((r) => r.speed_kmh === v).map((r) => scale * r[key]))) };
}
function pointText(fraction, length) {
  if (fraction === undefined || fraction === null) return "";
  return length ? `x = ${fmt(fraction * length, 4)} m (${fmt(fraction, 4)} L)` : `${fmt(fraction, 4)} L`;
}

// ---------------------------------------------------------------- a run
function showRun(run, view) {
  const res = run.result, rows = res.results, groups = byTrain(rows);
  const length = view ? view.length : null;
  const points = view ? view.points : [];
  const g = governing(rows, "max_acceleration"), gd = governing(rows, "max_displacement");
  const accAt = g.max_acceleration_position !== undefined ? g.max_acceleration_position : (points.length === 1 ? points[0].position : null);
  const dispAt = gd.max_displacement_position !== undefined ? gd.max_displacement_position : (points.length === 1 ? points[0].position : null);
  const trackKind = (parseCaseTrack(run) || "");
  const limits = LIMITS.filter(([, , k]) => !trackKind || k === trackKind);
  const verdicts = limits.map(([lim, , k]) => `${g.max_acceleration <= lim ? "within" : "above"} ${lim} m/s² (${k})`).join(", ");
  $("glance").innerHTML =
    `<div class="gov" id="governing" data-train="${escapeHtml(g.train)}" data-speed="${g.speed_kmh}">` +
    `<span class="big">max |a| ${fmt(g.max_acceleration)} m/s²</span> ${verdicts}<br>` +
    `governs: <b>${escapeHtml(g.train)}</b> at <b>${fmt(g.speed_kmh, 6)} km/h</b>` +
    (accAt !== null ? `, at ${pointText(accAt, length)}` : "") + ` (model ${escapeHtml(res.model)})</div>` +
    `<div class="gov">max |w| ${fmt(1e3 * gd.max_displacement)} mm by ${escapeHtml(gd.train)} at ${fmt(gd.speed_kmh, 6)} km/h` +
    (dispAt !== null ? `, at ${pointText(dispAt, length)}` : "") + `</div>` +
    `<div class="small">${rows.length} passages, ${groups.size} train${groups.size === 1 ? "" : "s"}</div>`;
  // governing sentence kept in plain text too, for scripts and the tests
  $("governing").dataset.text = `Largest acceleration ${fmt(g.max_acceleration)} m/s² by ${g.train} at ${fmt(g.speed_kmh, 6)} km/h`;
  const speeds = [...new Set(rows.map((r) => r.speed_kmh))].sort((a, b) => a - b);
  const mode = speeds.length > 1 ? "lines+markers" : "markers";
  const colors = seriesColors(groups.size);
  const acc = [], disp = [];
  [...groups].forEach(([name, rs], i) => {
    const style = { color: colors[i] };
    acc.push({ name, x: rs.map((r) => r.speed_kmh), y: rs.map((r) => r.max_acceleration), mode, type: "scatter", line: style, marker: style });
    disp.push({ name, x: rs.map((r) => r.speed_kmh), y: rs.map((r) => 1e3 * r.max_displacement), mode, type: "scatter", line: style, marker: style });
  });
  if (groups.size > 1) {
    acc.push(Object.assign({ name: "envelope", mode, line: { color: "black", width: 3 } }, envelope(rows, "max_acceleration", 1)));
    disp.push(Object.assign({ name: "envelope", mode, line: { color: "black", width: 3 } }, envelope(rows, "max_displacement", 1e3)));
  }
  const lo = speeds[0], hi = speeds[speeds.length - 1];
  const span = hi > lo ? [lo, hi] : [lo - 5, hi + 5];
  LIMITS.forEach(([lim, name], i) => acc.push({ name, x: span, y: [lim, lim], mode: "lines", line: { dash: "dash", color: LIMIT_COLORS[i % LIMIT_COLORS.length] } }));
  acc.push({ name: `governing: ${g.train} at ${fmt(g.speed_kmh, 6)} km/h`, x: [g.speed_kmh], y: [g.max_acceleration], mode: "markers",
    marker: { size: 14, symbol: "star", color: "#c00" } });
  const layout = (title, y) => ({ title: { text: title }, xaxis: { title: { text: "speed [km/h]" } }, yaxis: { title: { text: y }, rangemode: "tozero" },
    margin: { t: 40, r: 10 }, legend: { orientation: "h", y: -0.2 } });
  Plotly.newPlot("plot-acc", acc, layout("Max deck acceleration", "max |a| [m/s²]"), { responsive: true });
  Plotly.newPlot("plot-disp", disp, layout("Max displacement", "max |w| [mm]"), { responsive: true });
  $("results-csv").href = `/api/jobs/${run.id}/results.csv`;
  state.rows = rows; state.page = 0;
  showRows();
  const hist = res.model !== "der" && res.model !== "lir" && !rows[0].train.includes(" + ");
  $("history-box").hidden = !hist;
  $("history-train").innerHTML = [...groups.keys()].map((n) => `<option>${escapeHtml(n)}</option>`).join("");
  $("history-train").value = g.train;
  $("history-speed").innerHTML = speeds.map((v) => `<option value="${v}">${v}</option>`).join("");
  $("history-speed").value = String(g.speed_kmh);
  $("history-position").innerHTML = points.map((p) => `<option value="${p.position}">${escapeHtml(pointText(p.position, length))}</option>`).join("");
  if (accAt !== null && points.some((p) => p.position === accAt)) $("history-position").value = String(accAt);
  Plotly.purge("plot-history"); Plotly.purge("plot-contact");
  updateHistoryLink();
}

function parseCaseTrack(run) {
  const m = /\[check\][^[]*?\btrack\s*=\s*"([^"]+)"/s.exec(run.case_toml || "");
  return m ? m[1] : null;
}

function showRows() {
  const rows = state.rows;
  const cols = [];
  for (const r of rows) for (const k of Object.keys(r)) if (!cols.includes(k) && !SAME_AS[k]) cols.push(k);
  const pages = Math.max(1, Math.ceil(rows.length / PAGE_ROWS));
  state.page = Math.min(Math.max(0, state.page), pages - 1);
  const first = state.page * PAGE_ROWS, shown = rows.slice(first, first + PAGE_ROWS);
  $("rows").querySelector("thead").innerHTML = "<tr>" + cols.map((c) => `<th data-key="${c}">${escapeHtml(column(c)[0])}</th>`).join("") + "</tr>";
  $("rows").querySelector("tbody").innerHTML = shown.map((r) => "<tr>" + cols.map((c) =>
    `<td>${escapeHtml(r[c] === undefined ? "" : column(c)[1](r[c]))}</td>`).join("") + "</tr>").join("");
  $("rows-pager").innerHTML = `rows ${rows.length ? first + 1 : 0}-${first + shown.length} of ${rows.length} ` +
    `<button data-page="first" ${state.page === 0 ? "disabled" : ""}>first</button>` +
    `<button data-page="prev" ${state.page === 0 ? "disabled" : ""}>previous</button>` +
    ` page <span id="page-number">${state.page + 1}</span> of ${pages} ` +
    `<button data-page="next" ${state.page >= pages - 1 ? "disabled" : ""}>next</button>` +
    `<button data-page="last" ${state.page >= pages - 1 ? "disabled" : ""}>last</button>`;
}

function turnPage(which) {
  const pages = Math.ceil(state.rows.length / PAGE_ROWS);
  state.page = { first: 0, prev: state.page - 1, next: state.page + 1, last: pages - 1 }[which];
  showRows();
}

// ---------------------------------------------------------------- time history
function historyParams() {
  return { train: $("history-train").value, speed_kmh: $("history-speed").value, position: $("history-position").value };
}
function updateHistoryLink() {
  if (!state.current) return;
  $("history-csv").href = `/api/jobs/${state.current.id}/history.csv` + q(historyParams());
}

function historyTitle(h) {
  return `${h.train} at ${fmt(h.speed_kmh, 6)} km/h, reading point x = ${fmt(h.position_m, 4)} m (${fmt(h.position, 4)} L, L = ${fmt(h.length, 4)} m)`;
}

async function showHistory() {
  const run = state.current;
  $("history-status").textContent = "computing...";
  let h;
  try { h = await api("GET", `/api/jobs/${run.id}/history` + q(historyParams())); }
  catch (e) { $("history-status").textContent = (e.body && e.body.error) || e.message; return; }
  $("history-status").textContent = `${h.time.length} time steps`;
  Plotly.newPlot("plot-history", [
    { name: "displacement [mm]", x: h.time, y: h.displacement.map((w) => 1e3 * w), xaxis: "x", yaxis: "y" },
    { name: "acceleration [m/s²]", x: h.time, y: h.acceleration, xaxis: "x2", yaxis: "y2" },
  ], { title: { text: historyTitle(h) },
    grid: { rows: 2, columns: 1, pattern: "independent" }, xaxis2: { title: { text: "time [s]" }, matches: "x" },
    yaxis: { title: { text: "w [mm]" } }, yaxis2: { title: { text: "a [m/s²]" } }, margin: { t: 40, r: 10 },
    legend: { orientation: "h", y: -0.15 } }, { responsive: true });
  if (!h.contact_force_ratios) { Plotly.purge("plot-contact"); $("plot-contact").textContent = "Travelling loads: the contact forces equal the axle loads (F/P = 1)."; return; }
  $("plot-contact").textContent = "";
  const n = h.contact_force_ratios.length;
  const row = run.result.results.find((r) => r.train === h.train && String(r.speed_kmh) === String(h.speed_kmh));
  const shown = new Set([1, n, row ? row.min_contact_force_axle : 1]);
  const colors = seriesColors(n);
  const traces = h.contact_force_ratios.map((col, k) => ({ name: `axle ${k + 1}`, x: h.time, y: col, line: { color: colors[k] },
    visible: shown.has(k + 1) ? true : "legendonly" }));
  Plotly.newPlot("plot-contact", traces, { title: { text: "Wheel-rail contact force F/P per axle (click the legend to show others)" },
    xaxis: { title: { text: "time [s]" } }, yaxis: { title: { text: "F/P [-]" } }, margin: { t: 40, r: 10 } }, { responsive: true });
}

// ---------------------------------------------------------------- a check
function showCheck(run) {
  const c = run.result, d = run.details || {};
  const gov = (c.checks || []).find((k) => /acceleration/i.test(k.name));
  const failing = (c.checks || []).filter((k) => !k.pass).map((k) => k.name);
  const damping = d.damping_source ? `damping used: ${fmt(c.damping, 4)}, ${d.damping_given ? "given in the case" : "EN 1991-2 Table 6.6 + Δζ"} (${d.damping_source})`
    : `damping used: ${fmt(c.damping, 4)}`;
  $("check-glance").innerHTML =
    `<span id="verdict" class="verdict ${c.pass ? "pass" : "fail"}">${c.pass ? "PASS" : "FAIL"}</span>` +
    `<div class="gov">max deck acceleration <b>${fmt(c.max_acceleration)} m/s²</b> against the limit <b>${fmt(c.acceleration_limit)} m/s²</b>` +
    ` by <b>${escapeHtml(c.governing_train)}</b> at <b>${fmt(c.governing_speed_kmh, 6)} km/h</b>` +
    (d.governing_position !== null && d.governing_position !== undefined ? `, at ${pointText(d.governing_position, d.length)}` : "") +
    `; φ'dyn = ${fmt(c.phi_dyn, 4)}</div>` +
    (failing.length ? `<div class="gov fail">failing: ${failing.map(escapeHtml).join(", ")}</div>` : "") +
    `<div class="small" id="check-damping">${escapeHtml(damping)}; ${c.modes} modes; trains: ${escapeHtml((c.trains || []).join(", "))}` +
    (d.positions_m && d.positions_m.length ? `; reading points x = ${d.positions_m.map((x) => fmt(x, 4)).join(", ")} m` : "") + "</div>";
  if (gov) $("check-glance").dataset.governing = gov.name;
  $("checks").querySelector("thead").innerHTML = "<tr><th>check</th><th>value</th><th>limit</th><th>verdict</th><th>clause</th></tr>";
  $("checks").querySelector("tbody").innerHTML = c.checks.map((k) =>
    `<tr><td>${escapeHtml(k.name)}</td><td>${fmt(k.value, 5)}</td><td>${fmt(k.limit, 5)}</td>` +
    `<td class="${k.pass ? "pass" : "fail"}">${k.pass ? "pass" : "FAIL"}</td><td>${escapeHtml(k.clause)}</td></tr>`).join("");
  $("checks-csv").href = `/api/jobs/${run.id}/checks.csv`;
  $("report-link").href = `/api/jobs/${run.id}/report.html`;
  $("report").src = `/api/jobs/${run.id}/report.html`;
}

// ---------------------------------------------------------------- runs compared
// what tells the compared runs apart: the keys of their cases that differ ("bridge.frequency = 4")
function flatKeys(t, prefix, out) {
  for (const [k, v] of Object.entries(t)) {
    const path = prefix ? `${prefix}.${k}` : k;
    if (v && typeof v === "object" && !Array.isArray(v)) flatKeys(v, path, out); else out[path] = JSON.stringify(v);
  }
  return out;
}
function differences(cases) {
  const flat = cases.map((c) => flatKeys(c, "", {}));
  const keys = [...new Set(flat.flatMap((f) => Object.keys(f)))];
  const differ = keys.filter((k) => new Set(flat.map((f) => f[k])).size > 1);
  return flat.map((f) => differ.slice(0, 4).map((k) => `${k} = ${f[k] === undefined ? "(not given)" : f[k].replace(/^"(.*)"$/, "$1")}`).join(", ")
    + (differ.length > 4 ? ", ..." : ""));
}

async function showCompare(ids) {
  if (ids.length < 2) { $("compare-box").hidden = true; return; }
  const runs = await Promise.all(ids.map((id) => api("GET", `/api/jobs/${id}`)));
  runs.sort((a, b) => a.created - b.created);  // oldest first, as they were run
  const cases = await Promise.all(runs.map((r) => api("POST", "/api/case/parse", r.case_toml).then((d) => d.case)));
  const diff = differences(cases);
  const colors = seriesColors(runs.length);
  const acc = [], disp = [];
  runs.forEach((r, i) => {
    const label = `${diff[i] || r.title} (${r.id.slice(0, 6)})`;
    const style = { color: colors[i] };
    const hover = { hovertext: r.title, hoverinfo: "x+y+text+name" };
    acc.push(Object.assign({ name: label, mode: "lines+markers", line: style, marker: style }, hover, envelope(r.result.results, "max_acceleration", 1)));
    disp.push(Object.assign({ name: label, mode: "lines+markers", line: style, marker: style }, hover, envelope(r.result.results, "max_displacement", 1e3)));
  });
  const layout = (title, y) => ({ title: { text: title }, xaxis: { title: { text: "speed [km/h]" } }, yaxis: { title: { text: y }, rangemode: "tozero" },
    margin: { t: 40, r: 10 }, legend: { orientation: "h", y: -0.25 } });
  $("compare-box").hidden = false;
  $("compare-what").textContent = runs.map((r, i) => `${r.id.slice(0, 6)}: ${r.title}`).join(" · ");
  Plotly.newPlot("plot-compare-acc", acc, layout("Envelopes of max deck acceleration over the trains of each run", "max |a| [m/s²]"), { responsive: true });
  Plotly.newPlot("plot-compare-disp", disp, layout("Envelopes of max displacement", "max |w| [mm]"), { responsive: true });
}
