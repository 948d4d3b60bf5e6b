// trainbridge web app: the case form, built from the JSON Schema of the case file
// (GET /api/case/schema, the description the command line's parser is built from).
//
// The case is a dict of tables {table: {key: value}} as in the TOML file. Every key of
// the schema has a field; a key a file gives that no field shows (for the bridge type
// chosen, or unknown to the schema) is kept as it came and shown as TOML ("kept from
// the uploaded file"), editable. caseData() = the fields + the kept keys; caseToml()
// writes it. Upload then download gives the same tables.
"use strict";

const FORM = { fields: [], byPath: new Map(), kept: {}, variantKey: "type", tables: [], variantGiven: {} };

// keys whose value names a file of the upload folder, and keys that take train names
const FILE_KEYS = new Set(["bridge.file", "train.file", "train.second.file", "track.profile"]);
const TRAIN_KEYS = new Set(["train.name", "train.second.name", "check.trains"]);
const GROUPS = { "bridge.torsional_stiffness": "torsion", "bridge.polar_mass_moment": "torsion",
  "bridge.torsion_modes": "torsion", "bridge.half_width": "torsion" };
const GROUP_TITLES = { torsion: "Torsion (the three keys together, or none) and deck width" };
const OPEN_TABLES = new Set(["bridge", "train", "speeds", "output"]);  // the others open when clicked or given
const TABLE_TITLES = { bridge: "Bridge", train: "Trains", "train.second": "Second train, on the other track (travelling loads)",
  speeds: "Speeds [km/h]", output: "Reading points", analysis: "Analysis", track: "Rails", check: "Eurocode check (EN 1991-2, EN 1990 A2)" };

// ---------------------------------------------------------------- schema -> fields
function resolveRef(root, s) {
  let guard = 0;
  while (s && s.$ref && guard++ < 20) {
    let t = root;
    for (const p of s.$ref.replace(/^#\//, "").split("/")) t = t[p];
    const { $ref, ...rest } = s;  // eslint-disable-line no-unused-vars
    s = Object.assign({}, t, rest);
  }
  return s;
}

function alternatives(root, s) {
  s = resolveRef(root, s);
  const alts = s.anyOf || s.oneOf;
  if (alts) return alts.flatMap((a) => alternatives(root, a));
  if (Array.isArray(s.type)) return s.type.map((t) => Object.assign({}, s, { type: t }));
  return [s];
}

function isObjectSchema(root, s) {
  return alternatives(root, s).some((a) => a.type === "object" || a.properties);
}

// what values a key takes: kinds, choices of strings, kinds of list items
function describeValue(root, s) {
  const out = { kinds: new Set(), choices: [], itemKinds: new Set(), itemChoices: [] };
  for (const a of alternatives(root, s)) {
    if (a.type === "null") continue;
    if (a.enum) { out.kinds.add("string"); out.choices.push(...a.enum.filter((v) => typeof v === "string")); continue; }
    if (a.const !== undefined) { out.kinds.add(typeof a.const === "string" ? "string" : typeof a.const); if (typeof a.const === "string") out.choices.push(a.const); continue; }
    if (a.type === "array") {
      out.kinds.add("array");
      const inner = describeValue(root, a.items || {});
      inner.kinds.forEach((k) => out.itemKinds.add(k));
      out.itemChoices.push(...inner.choices);
      continue;
    }
    if (a.type) out.kinds.add(a.type);
  }
  if (out.kinds.size === 0) out.kinds.add("string");
  return out;
}

// a key's description and unit: on the key, or on the alternative that is not null
function annotation(root, s, name) {
  s = resolveRef(root, s);
  if (s[name] !== undefined) return s[name];
  for (const a of s.anyOf || s.oneOf || []) {
    const v = annotation(root, a, name);
    if (v !== undefined) return v;
  }
  return undefined;
}
function text(s) { return (s && s.description) || ""; }

// the variants of a table that is a union of objects told apart by one key ("type")
function objectVariants(root, s) {
  const objs = alternatives(root, s).filter((a) => a.properties);
  if (objs.length < 2) return null;
  const key = (resolveRef(root, s).discriminator || {}).propertyName || FORM.variantKey;
  const variants = [];
  for (const o of objs) {
    const d = o.properties[key] ? describeValue(root, o.properties[key]) : { choices: [] };
    const def = o.properties[key] && resolveRef(root, o.properties[key]).default;
    const names = d.choices.length ? d.choices : (def !== undefined ? [def] : []);
    variants.push({ names, schema: o, isDefault: def !== undefined });
  }
  return { key, variants };
}

function buildFields(schema) {
  const fields = [];
  const tables = [];
  const walk = (tableName, s, parentTitle) => {
    const union = objectVariants(schema, s);
    const table = { name: tableName, title: TABLE_TITLES[tableName] || `[${tableName}]`,
      description: union ? "" : (annotation(schema, s, "description") || "").replace(/``/g, ""), union: null, fields: [], sub: [] };
    tables.push(table);
    const props = new Map();  // key -> {schema, variants: [names] | null}
    if (union) {
      table.union = { key: union.key, names: union.variants.flatMap((v) => v.names),
        default: (union.variants.find((v) => v.isDefault && v.names.length) || union.variants[0]).names[0] };
      for (const v of union.variants) {
        for (const [k, ps] of Object.entries(v.schema.properties)) {
          if (!props.has(k)) props.set(k, { schema: ps, variants: [] });
          props.get(k).variants.push(...v.names);
        }
      }
    } else {
      const obj = alternatives(schema, s).find((a) => a.properties) || { properties: {} };
      for (const [k, ps] of Object.entries(obj.properties)) props.set(k, { schema: ps, variants: null });
      table.required = obj.required || [];
    }
    for (const [key, p] of props) {
      const path = `${tableName}.${key}`;
      if (isObjectSchema(schema, p.schema) && !describeValue(schema, p.schema).kinds.has("number")) {
        walk(path, p.schema, table.title);
        table.sub.push(path);
        continue;
      }
      const node2 = resolveRef(schema, p.schema);
      const f = Object.assign(describeValue(schema, p.schema), {
        path, table: tableName, key, description: annotation(schema, p.schema, "description") || "",
        unit: annotation(schema, p.schema, "unit") || "", choiceText: node2.descriptions || {},
        default: node2.default, variants: p.variants, group: GROUPS[path] || null,
      });
      if (union && key === union.key) { f.isVariantKey = true; f.choices = table.union.names; f.variants = null; }
      table.fields.push(f);
      fields.push(f);
    }
    // the variant key first, then the keys in the order the schema gives them
    table.fields.sort((a, b) => (b.isVariantKey ? 1 : 0) - (a.isVariantKey ? 1 : 0));
  };
  const top = resolveRef(schema, schema);
  for (const [name, s] of Object.entries(top.properties || {})) walk(name, s);
  return { fields, tables };
}

// ---------------------------------------------------------------- values <-> field text
function isNumeric(t) { return t !== "" && /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(t); }

function itemText(v) { return typeof v === "string" ? v : (typeof v === "number" ? numberText(v) : JSON.stringify(v)); }
function numberText(x) { return Number.isFinite(x) ? String(x) : String(x).replace("Infinity", "inf").replace("NaN", "nan"); }

function valueText(f, v) {
  if (v === undefined || v === null) return "";
  if (Array.isArray(v)) return v.length === 1 ? `[${itemText(v[0])}]` : v.map(itemText).join(", ");
  if (typeof v === "boolean") return v ? "true" : "false";
  if (typeof v === "object") return JSON.stringify(v);
  return itemText(v);
}

function parseItem(t, kinds) {
  if ((kinds.has("number") || kinds.has("integer")) && isNumeric(t)) return Number(t);
  if (kinds.has("boolean") && (t === "true" || t === "false")) return t === "true";
  if (!kinds.has("string") && isNumeric(t)) return Number(t);
  return t;
}

function textValue(f, raw) {
  const t = String(raw).trim();
  if (t === "") return undefined;
  const takesList = f.kinds.has("array");
  const onlyList = takesList && f.kinds.size === 1;
  const looksList = t.startsWith("[") || t.includes(",");
  if (takesList && (onlyList || looksList)) {
    const inner = t.replace(/^\[/, "").replace(/\]$/, "");
    const items = inner.split(",").map((s) => s.trim()).filter((s) => s !== "");
    const kinds = f.itemKinds.size ? f.itemKinds : new Set(["number", "string"]);
    return items.map((s) => parseItem(s.replace(/^"(.*)"$/, "$1"), kinds));
  }
  return parseItem(t, f.kinds);
}

// ---------------------------------------------------------------- TOML
function tomlScalar(v) {
  if (typeof v === "number") return numberText(v);
  if (typeof v === "boolean") return v ? "true" : "false";
  if (Array.isArray(v)) return "[" + v.map(tomlScalar).join(", ") + "]";
  if (v && typeof v === "object") return "{ " + Object.entries(v).map(([k, x]) => `${tomlKey(k)} = ${tomlScalar(x)}`).join(", ") + " }";
  return JSON.stringify(String(v));
}
function tomlKey(k) { return /^[A-Za-z0-9_-]+$/.test(k) ? k : JSON.stringify(k); }

function isTable(v) { return v && typeof v === "object" && !Array.isArray(v); }

function toToml(data, header) {
  let out = header || "";
  const emit = (path, t) => {
    const scalars = Object.entries(t).filter(([, v]) => !isTable(v));
    const subs = Object.entries(t).filter(([, v]) => isTable(v));
    if (scalars.length || !subs.length) {
      out += `\n[${path}]\n` + scalars.map(([k, v]) => `${tomlKey(k)} = ${tomlScalar(v)}`).join("\n") + (scalars.length ? "\n" : "");
    }
    for (const [k, v] of subs) emit(`${path}.${tomlKey(k)}`, v);
  };
  for (const [name, t] of Object.entries(data)) {
    if (isTable(t)) emit(tomlKey(name), t);
    else out = `${tomlKey(name)} = ${tomlScalar(t)}\n` + out;  // a top-level key: kept, the parser names it
  }
  return out;
}

// ---------------------------------------------------------------- the form itself
function fieldId(path) { return "f-" + path.replace(/\./g, "-").replace(/_/g, "-"); }

function fieldLabel(f) {
  const u = f.unit ? ` [${escapeHtml(f.unit)}]` : "";
  const d = f.description ? ` <span class="desc">${escapeHtml(f.description)}</span>` : "";
  return `<span class="key">${escapeHtml(f.key)}</span>${u}${d}`;
}

function fieldHtml(f) {
  const id = fieldId(f.path);
  const data = `id="${id}" data-field="${escapeHtml(f.path)}" data-path="${escapeHtml(f.path)}"`;
  let input;
  if (f.choices.length && !f.kinds.has("array") && !f.kinds.has("number")) {
    const opts = (f.isVariantKey ? [] : [["", "(not given)"]]).concat([...new Set(f.choices)].map((c) => [c, c]));
    input = `<select ${data}>` + opts.map(([v, t]) => `<option value="${escapeHtml(v)}"` +
      (f.choiceText[v] ? ` title="${escapeHtml(f.choiceText[v])}"` : "") + `>${escapeHtml(f.choiceText[v] ? `${t}: ${f.choiceText[v]}` : t)}</option>`).join("") + "</select>";
  } else if (f.kinds.has("boolean") && f.kinds.size === 1) {
    input = `<select ${data}><option value="">(not given)</option><option>true</option><option>false</option></select>`;
  } else {
    const ph = f.default !== undefined && f.default !== null ? `default ${valueText(f, f.default)}` : "";
    input = `<input ${data} placeholder="${escapeHtml(ph)}">`;
  }
  let extra = "";
  if (FILE_KEYS.has(f.path)) {
    extra = `<input type="file" class="file-for" data-for="${id}" id="${id}-upload">`;
  }
  if (TRAIN_KEYS.has(f.path)) {
    extra = `<select class="add-train" data-for="${id}" id="${id}-add"><option value="">add a train of the library...</option></select>`;
  }
  const cls = ["fld"];
  if (f.variants) cls.push("variant");
  return `<label class="${cls.join(" ")}" data-variants="${escapeHtml((f.variants || []).join(" "))}">${fieldLabel(f)}` +
    `${input}${extra}<span class="err" data-err-for="${escapeHtml(f.path)}"></span></label>`;
}

function tableHtml(table, tables) {
  const grouped = new Map();
  const plain = [];
  for (const f of table.fields) {
    if (f.group) { if (!grouped.has(f.group)) grouped.set(f.group, []); grouped.get(f.group).push(f); }
    else plain.push(f);
  }
  const fold = !OPEN_TABLES.has(table.name);
  let html = `<fieldset data-table="${escapeHtml(table.name)}"${fold ? ` class="fold closed" data-paths="${escapeHtml(table.name)}"` : ""}>` +
    `<legend>${fold ? '<button type="button" class="fold-toggle" aria-label="show or hide">▸</button> ' : ""}${escapeHtml(table.title)}</legend>`;
  if (table.description) html += `<p class="desc">${escapeHtml(table.description)}</p>`;
  html += plain.map(fieldHtml).join("");
  for (const [g, fs] of grouped) {
    const vs = [...new Set(fs.flatMap((f) => f.variants || []))];
    html += `<fieldset class="group variant fold closed" data-variants="${escapeHtml(vs.join(" "))}" data-paths="${escapeHtml(fs.map((f) => f.path).join(" "))}">` +
      `<legend><button type="button" class="fold-toggle" aria-label="show or hide">▸</button> ${escapeHtml(GROUP_TITLES[g] || g)}</legend>` + fs.map(fieldHtml).join("") + "</fieldset>";
  }
  for (const sub of table.sub) html += tableHtml(tables.find((t) => t.name === sub), tables);
  html += `<span class="err" data-err-for="${escapeHtml(table.name)}"></span></fieldset>`;
  return html;
}

function buildForm(schema) {
  const { fields, tables } = buildFields(schema);
  FORM.fields = fields; FORM.tables = tables;
  FORM.byPath = new Map(fields.map((f) => [f.path, f]));
  const top = tables.filter((t) => !t.name.includes("."));
  $("case-fields").innerHTML = top.map((t) => tableHtml(t, tables)).join("");
  for (const f of fields) f.el = $(fieldId(f.path));
  for (const sel of document.querySelectorAll(".add-train")) {
    const f = FORM.byPath.get($(sel.dataset.for).dataset.path);
    const only = [...new Set([...f.itemChoices, ...f.choices])];  // a key with its own list (the check's real trains)
    sel.innerHTML += (only.length ? only : state.library).map((n) => `<option value="${escapeHtml(n)}">${escapeHtml(n)}</option>`).join("");
    sel.addEventListener("change", () => {
      if (!sel.value) return;
      const target = $(sel.dataset.for);
      const have = target.value.replace(/^\[|\]$/g, "").split(",").map((s) => s.trim()).filter(Boolean);
      if (!have.includes(sel.value)) have.push(sel.value);
      target.value = have.length === 1 && sel.dataset.for !== fieldId("check.trains") ? have[0] : (have.length === 1 ? `[${have[0]}]` : have.join(", "));
      sel.value = "";
      formChanged();
    });
  }
  for (const up of document.querySelectorAll(".file-for")) {
    up.addEventListener("change", async () => {
      const file = up.files[0];
      if (!file) return;
      const target = $(up.dataset.for);
      try { target.value = await uploadFile(file); formChanged(); }
      catch (e) { showError(e.body || { error: e.message, field: target.dataset.path }); }
      up.value = "";
    });
  }
  $("case-fields").addEventListener("click", (ev) => {
    const legend = ev.target.closest("fieldset.fold > legend");
    if (legend) legend.parentElement.classList.toggle("closed");
  });
  showVariants();
}

// the variant chosen of every union table (the bridge type)
function variantOf(tableName) {
  const t = FORM.tables.find((x) => x.name === tableName);
  if (!t || !t.union) return null;
  const f = FORM.byPath.get(`${tableName}.${t.union.key}`);
  return (f && f.el.value) || t.union.default;
}

function fieldShown(f) {
  if (!f.variants) return true;
  return f.variants.includes(variantOf(f.table));
}

function showVariants() {
  for (const el of document.querySelectorAll("#case-fields .variant")) {
    const table = el.closest("fieldset[data-table]").dataset.table;
    const vs = el.dataset.variants.split(" ").filter(Boolean);
    el.hidden = vs.length > 0 && !vs.includes(variantOf(table));
  }
}

function setPath(data, path, v) {
  const parts = path.split(".");
  let t = data;
  for (const p of parts.slice(0, -1)) { if (!isTable(t[p])) t[p] = {}; t = t[p]; }
  t[parts[parts.length - 1]] = v;
}
function getPath(data, path) {
  let t = data;
  for (const p of path.split(".")) { if (!isTable(t) || !(p in t)) return undefined; t = t[p]; }
  return t;
}
function deepMerge(into, from) {
  for (const [k, v] of Object.entries(from)) {
    if (isTable(v) && isTable(into[k])) deepMerge(into[k], v);
    else into[k] = JSON.parse(JSON.stringify(v));
  }
  return into;
}

// the case as tables: every shown field with a value, then the kept keys
function caseData() {
  const data = {};
  for (const f of FORM.fields) {
    if (!fieldShown(f)) continue;
    const raw = f.el.value;
    const t = FORM.tables.find((x) => x.name === f.table);
    if (f.isVariantKey && raw === t.union.default && !FORM.variantGiven[f.table]) continue;  // left to its default
    const v = textValue(f, raw);
    if (v !== undefined) setPath(data, f.path, v);
  }
  deepMerge(data, FORM.kept);
  const order = FORM.tables.filter((t) => !t.name.includes(".")).map((t) => t.name);
  const out = {};
  for (const k of order) if (k in data) out[k] = data[k];
  for (const k of Object.keys(data)) if (!(k in out)) out[k] = data[k];  // unknown tables, kept
  return out;
}

function caseToml() {
  return toToml(caseData(), "# trainbridge case (SI units: m, kg, s, N; speeds in km/h)\n");
}

// fill the form from a case's tables; what no field writes back as it came is kept
function fillForm(data) {
  FORM.variantGiven = {};
  FORM.loaded = data;
  for (const f of FORM.fields) {
    const v = getPath(data, f.path);
    if (f.isVariantKey) {
      const t = FORM.tables.find((x) => x.name === f.table);
      const given = typeof v === "string" ? v.trim().toLowerCase() : v;
      if (v !== undefined) FORM.variantGiven[f.table] = true;
      f.el.value = t.union.names.includes(given) ? given : t.union.default;
      continue;
    }
    const shown = valueText(f, v);
    if (f.el.tagName === "SELECT" && ![...f.el.options].some((o) => o.value === shown)) {
      f.el.insertAdjacentHTML("beforeend", `<option>${escapeHtml(shown)}</option>`);
    }
    f.el.value = shown;
  }
  showVariants();
  for (const fs of document.querySelectorAll("#case-fields fieldset.fold")) {  // a table the case gives is open
    fs.classList.toggle("closed", !fs.dataset.paths.split(" ").some((p) => getPath(data, p) !== undefined));
  }
  const kept = JSON.parse(JSON.stringify(data));
  for (const f of FORM.fields) {
    const v = getPath(data, f.path);
    if (v === undefined || !fieldShown(f)) continue;
    const same = f.isVariantKey ? f.el.value === v : JSON.stringify(textValue(f, f.el.value)) === JSON.stringify(v);
    if (same) removePath(kept, f.path);
  }
  pruneEmpty(kept, data);
  FORM.kept = kept;
  showKept();
}

// a field the user edits writes its own value: its kept copy goes
function fieldEdited(el) {
  const path = el.dataset.path;
  if (!path) return;
  if (FORM.byPath.get(path)?.isVariantKey) FORM.variantGiven[path.split(".")[0]] = true;
  if (getPath(FORM.kept, path) !== undefined) { removePath(FORM.kept, path); pruneEmpty(FORM.kept, FORM.loaded || {}); showKept(); }
}

function removePath(data, path) {
  const parts = path.split(".");
  let t = data;
  for (const p of parts.slice(0, -1)) { if (!isTable(t[p])) return; t = t[p]; }
  delete t[parts[parts.length - 1]];
}
function pruneEmpty(kept, data) {
  // drop tables the fields emptied, but keep a table the file gave empty
  for (const [k, v] of Object.entries(kept)) {
    if (!isTable(v)) continue;
    const given = isTable(data[k]) ? data[k] : null;
    pruneEmpty(v, given || {});
    if (Object.keys(v).length === 0 && !(given && Object.keys(given).length === 0)) delete kept[k];
  }
}

function showKept() {
  const box = $("kept");
  const n = countKeys(FORM.kept);
  box.hidden = n === 0;
  $("kept-toml").value = n ? toToml(FORM.kept).trim() + "\n" : "";
  $("kept-summary").textContent = n ? `${n} key${n === 1 ? "" : "s"} kept from the uploaded file (no field of the form shows ${n === 1 ? "it" : "them"}); written as they came:` : "";
}
function countKeys(t) {
  let n = 0;
  for (const v of Object.values(t)) n += isTable(v) ? (Object.keys(v).length ? countKeys(v) : 1) : 1;
  return n;
}

async function keptEdited() {
  const textValue_ = $("kept-toml").value;
  try {
    FORM.kept = textValue_.trim() ? (await api("POST", "/api/case/parse", textValue_)).case : {};
    $("kept-error").textContent = "";
    formChanged();
  } catch (e) { $("kept-error").textContent = (e.body && e.body.error) || e.message; }
}
