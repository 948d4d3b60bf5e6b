// trainbridge web app: wiring of the page (form.js builds the case, view.js draws the
// bridge, results.js shows what a run or a check gives). Speaks only the HTTP API of
// trainbridge.web.server; SI units except speeds (km/h).
"use strict";

const $ = (id) => document.getElementById(id);
const state = { uploadId: null, job: null, events: null, current: null, library: [], timer: null,
  rows: [], page: 0, view: null, seq: 0 };

// ---------------------------------------------------------------- talking to the server
async function api(method, url, body, type) {
  const opts = { method, headers: {} };
  if (body !== undefined) { opts.body = body; opts.headers["Content-Type"] = type || "application/toml"; }
  const resp = await fetch(url, opts);
  const isJson = (resp.headers.get("content-type") || "").includes("json");
  const data = isJson ? await resp.json() : await resp.text();
  if (!resp.ok) { const e = new Error(data.error || resp.statusText); e.body = data; e.status = resp.status; throw e; }
  return data;
}
const q = (params) => "?" + new URLSearchParams(Object.entries(params).filter(([, v]) => v !== null && v !== undefined && v !== "")).toString();

async function uploadFile(file) {
  if (!state.uploadId) state.uploadId = (await api("POST", "/api/uploads")).id;
  const name = file.name.replace(/[^A-Za-z0-9._-]/g, "_").replace(/^[._-]+/, "").replace(/\.\.+/g, ".") || "file";
  await api("PUT", `/api/uploads/${state.uploadId}/${encodeURIComponent(name)}`, file, "application/octet-stream");
  return name;
}
function escapeHtml(s) { return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c])); }

// ---------------------------------------------------------------- messages next to the field
function clearErrors() {
  for (const e of document.querySelectorAll("#builder .err:not(#kept-error)")) e.textContent = "";
  for (const e of document.querySelectorAll(".invalid")) e.classList.remove("invalid");
}

// the field a message names, or the nearest table that has a box (bridge.supports[1] -> bridge.supports)
function errorBox(field) {
  let f = field;
  while (f) {
    const box = document.querySelector(`#builder .err[data-err-for="${CSS.escape(f)}"]`);
    for (let fs = box && box.closest("fieldset.fold.closed"); fs; fs = fs.parentElement.closest("fieldset.fold.closed")) {
      fs.classList.remove("closed");  // the field a message names is shown
    }
    if (box && (box.parentElement.offsetParent !== null || f === "case")) return [box, f];  // an empty box is not displayed: its field is
    const cut = Math.max(f.lastIndexOf("."), f.lastIndexOf("["));
    f = cut > 0 ? f.slice(0, cut) : "";
  }
  return [$("case-error"), "case"];
}

function showError(body) {
  clearErrors();
  const field = (body && body.field) || "case";
  const line = (body && body.error) || String(body);
  const reason = line.replace(/^trainbridge: (error: )?/, "");
  const [box, found] = errorBox(field);
  const input = document.querySelector(`#builder [data-field="${CSS.escape(found)}"]`);
  if (input) input.classList.add("invalid");
  box.textContent = reason;
  $("case-status").textContent = "";
}

// ---------------------------------------------------------------- validation as the user types
function formChanged() {
  showVariants();
  dampingNote();
  state.seq = (state.seq || 0) + 1;
  clearTimeout(state.timer);
  state.timer = setTimeout(checkCase, 300);
}

// which damping the Eurocode check will take, said next to its button
function dampingNote() {
  const f = FORM.byPath.get("bridge.damping");
  const given = f && fieldShown(f) ? f.el.value.trim() : "";
  const kept = getPath(FORM.kept, "bridge.damping");
  const v = given || (kept === undefined ? "" : JSON.stringify(kept));
  $("check-damping-note").textContent = v
    ? `The check takes the damping of the case (${v}); leave bridge.damping empty for EN 1991-2 Table 6.6 + Δζ.`
    : "The check takes the damping of EN 1991-2 Table 6.6 + Δζ (the case gives none).";
}

// validate and draw the case; then the page's state is marked as checked (for scripts and tests)
async function checkCase() {
  const seq = state.seq;
  try { await Promise.all([validate(), refreshView()]); }
  finally { if (seq === state.seq) $("case-status").dataset.validated = String(seq); }
}

// a case runs, or (without damping, trains or speeds) only the Eurocode check takes it
const CHECK_ONLY = new Set(["bridge.damping", "train", "speeds"]);
async function validate() {
  const toml = caseToml();
  try {
    const d = await api("POST", "/api/validate" + q({ uploads: state.uploadId, kind: "run" }), toml);
    clearErrors();
    $("case-status").textContent = `Valid: ${d.passages} passage${d.passages === 1 ? "" : "s"} (${d.title})` +
      d.notes.map((n) => `. Note: ${n}`).join("");
    $("case-status").dataset.kind = "run";
    return true;
  } catch (e) {
    const body = e.body || { error: e.message };
    if (CHECK_ONLY.has(body.field) && /missing/.test(body.error || "")) {
      try {
        const d = await api("POST", "/api/validate" + q({ uploads: state.uploadId, kind: "check", speed_step_kmh: $("check-step").value.trim() || "1" }), toml);
        clearErrors();
        $("case-status").textContent = `Valid for the Eurocode check: ${d.title}. A run needs ${body.field} (${body.error.replace(/^.*?: error: /, "")})`;
        $("case-status").dataset.kind = "check";
        return true;
      } catch (e2) { showError(e2.body || { error: e2.message }); return false; }
    }
    showError(body);
    return false;
  }
}

// ---------------------------------------------------------------- jobs
async function submit(kind) {
  const params = { kind, uploads: state.uploadId };
  if (kind === "check") { params.speed_step_kmh = $("check-step").value.trim(); params.maintenance = $("check-maintenance").value; }
  $("progress").hidden = false; $("progress-bar").removeAttribute("value"); $("progress-text").textContent = `starting the ${kind}...`;
  let job;
  try { job = await api("POST", "/api/jobs" + q(params), caseToml()); }
  catch (e) { $("progress").hidden = true; showError(e.body || { error: e.message }); return; }
  clearErrors();
  follow(job);
}

function follow(job) {
  state.job = job.id;
  $("progress").hidden = false; $("progress-bar").value = 0; $("progress-text").textContent = "queued";
  $("cancel").disabled = false;
  if (state.events) state.events.close();
  const es = new EventSource(`/api/jobs/${job.id}/events`);
  state.events = es;
  es.addEventListener("progress", (ev) => {
    const s = JSON.parse(ev.data);
    $("progress-bar").max = Math.max(1, s.total); $("progress-bar").value = s.done;
    $("progress-text").textContent = `${s.status}: ${s.done}/${s.total} passages` + (s.elapsed ? `, ${s.elapsed.toFixed(1)} s` : "");
  });
  es.addEventListener("end", async (ev) => {
    es.close(); state.events = null;
    const s = JSON.parse(ev.data);
    $("cancel").disabled = true;
    $("progress-bar").max = 1; $("progress-bar").value = s.status === "done" ? 1 : 0;
    $("progress-text").textContent = s.status + (s.elapsed ? ` in ${s.elapsed.toFixed(1)} s` : "");
    if (s.status === "failed") showError(s.error);
    if (s.status === "done") await openRun(job.id, false);
    await refreshRuns();
  });
  es.onerror = () => { $("progress-text").textContent += " (connection lost)"; es.close(); };
}

async function refreshRuns() {
  const d = await api("GET", "/api/jobs");
  const ticked = new Set([...document.querySelectorAll("#runs input[data-compare]:checked")].map((b) => b.dataset.compare));
  const tbody = $("runs").querySelector("tbody");
  tbody.innerHTML = "";
  for (const r of d.stored) {
    const tr = document.createElement("tr");
    const when = new Date(r.finished * 1000).toLocaleString();
    const comparable = r.kind === "run" && r.status === "done";
    tr.innerHTML = `<td>${comparable ? `<input type="checkbox" data-compare="${r.id}"${ticked.has(r.id) ? " checked" : ""} aria-label="compare this run">` : ""}</td>` +
      `<td>${when}</td><td>${escapeHtml(r.title)}</td><td class="${r.status === "done" ? "pass" : "fail"}">${r.status}</td>` +
      `<td>${r.elapsed.toFixed(1)}</td><td><button data-open="${r.id}">open</button> <button data-delete="${r.id}">delete</button></td>`;
    tbody.appendChild(tr);
  }
}

function comparedIds() {
  return [...document.querySelectorAll("#runs input[data-compare]:checked")].map((b) => b.dataset.compare);
}

async function openRun(id, refill = true) {
  const run = await api("GET", `/api/jobs/${id}`);
  state.current = run;
  if (refill) {
    state.uploadId = run.upload_id || null;
    const parsed = await api("POST", "/api/case/parse", run.case_toml);
    fillForm(parsed.case);
    $("upload-note").textContent = `Opened the case of run ${run.id}.`;
    formChanged();
  }
  if (run.status === "failed") { showError(run.error); return; }
  let view = null;
  try { view = await api("POST", "/api/case/view" + q({ uploads: run.upload_id }), run.case_toml); } catch (e) { view = null; }
  $("results").hidden = false;
  $("results-title").textContent = run.title;
  $("run-results").hidden = run.kind !== "run";
  $("check-results").hidden = run.kind !== "check";
  if (run.kind === "run") showRun(run, view); else showCheck(run);
  $("results").dataset.shown = run.id;
  $("results").scrollIntoView({ block: "start" });
}

// ---------------------------------------------------------------- upload and download of the case
async function uploadCase(file) {
  const text = await file.text();
  const d = await api("POST", "/api/case/parse", text);
  fillForm(d.case);
  clearErrors();
  const n = countKeys(FORM.kept);
  $("upload-note").textContent = `Read ${file.name}: ${countKeys(d.case) - n} key${countKeys(d.case) - n === 1 ? "" : "s"} on the form` +
    (n ? `, ${n} kept as they came (below).` : ".");
  formChanged();
}

function downloadCase() {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([caseToml()], { type: "application/toml" }));
  a.download = "case.toml"; a.click(); URL.revokeObjectURL(a.href);
}

// ---------------------------------------------------------------- start
async function init() {
  const [lib, schema, limits] = await Promise.all([api("GET", "/api/trains"), api("GET", "/api/case/schema"), api("GET", "/api/limits")]);
  setLimits(limits.acceleration);
  state.library = lib.trains.map((t) => t.name).concat(["hslm-b"]);
  state.models = lib.models;
  buildForm(schema);
  $("case").addEventListener("input", (ev) => { fieldEdited(ev.target); formChanged(); });
  $("case").addEventListener("change", (ev) => { fieldEdited(ev.target); formChanged(); });
  $("kept-toml").addEventListener("change", keptEdited);
  $("run").addEventListener("click", () => submit("run"));
  $("check").addEventListener("click", () => submit("check"));
  $("cancel").addEventListener("click", () => state.job && api("POST", `/api/jobs/${state.job}/cancel`).catch(() => {}));
  $("download-toml").addEventListener("click", downloadCase);
  $("new-case").addEventListener("click", () => { fillForm(DEFAULT_CASE); $("upload-note").textContent = ""; formChanged(); });
  $("upload-toml").addEventListener("change", async () => {
    const f = $("upload-toml").files[0];
    if (!f) return;
    try { await uploadCase(f); } catch (e) { showError(e.body || { error: e.message }); }
    $("upload-toml").value = "";
  });
  $("runs").addEventListener("click", async (ev) => {
    const t = ev.target;
    if (t.dataset.open) await openRun(t.dataset.open);
    if (t.dataset.delete) { await api("DELETE", `/api/jobs/${t.dataset.delete}`); await refreshRuns(); showCompare(comparedIds()); }
  });
  $("runs").addEventListener("change", (ev) => { if (ev.target.dataset.compare) showCompare(comparedIds()); });
  $("rows-pager").addEventListener("click", (ev) => { if (ev.target.dataset.page) turnPage(ev.target.dataset.page); });
  $("history-show").addEventListener("click", showHistory);
  for (const id of ["history-train", "history-speed", "history-position"]) $(id).addEventListener("change", updateHistoryLink);
  fillForm(DEFAULT_CASE);
  dampingNote();
  await refreshRuns();
  await checkCase();
  document.body.dataset.ready = "1";
}

// the case a new page starts from (a simply supported deck under HSLM-A4); no damping
// is filled in: a run asks for one, the check then takes EN 1991-2 Table 6.6 + Δζ
const DEFAULT_CASE = {
  bridge: { span: 18.7, mass_per_length: 11500, frequency: 7 },
  train: { name: "hslm-a4", model: "moving-loads" },
  speeds: { start: 200, stop: 300, step: 10 },
};

init();
