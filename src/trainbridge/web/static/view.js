// trainbridge web app: the bridge of the case, drawn to scale, and its mode shapes.
// Reads POST /api/case/view (SI units: m, Hz, kg; eccentricities from the deck axis).
"use strict";

const SVG = "http://www.w3.org/2000/svg";

function svgEl(name, attrs, textContent) {
  const el = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs || {})) el.setAttribute(k, v);
  if (textContent !== undefined) el.textContent = textContent;
  return el;
}

const fmtLen = (x) => Number(x.toPrecision(4)).toString();

// elevation (spans, supports, reading points) above the plan (deck width, track lines),
// both at one scale in metres
function drawDeck(v) {
  const box = $("deck-drawing");
  box.innerHTML = "";
  const W = Math.max(480, box.clientWidth || 640), pad = 40;
  const s = (W - 2 * pad) / v.length;  // px per m, the same both ways
  const hw = v.half_width;
  const ecc = v.lines.map((l) => Math.abs(l.eccentricity));
  const halfShown = hw || Math.max(3, ...ecc.map((e) => e + 1));
  const planH = 2 * halfShown * s;
  const H = 120 + planH + 40;
  const svg = svgEl("svg", { width: W, height: H, viewBox: `0 0 ${W} ${H}`, role: "img",
    "aria-label": `the deck to scale: ${v.spans.length} span(s), ${fmtLen(v.length)} m` });
  const X = (x) => pad + x * s;
  // elevation
  const yDeck = 40;
  svg.appendChild(svgEl("text", { x: 4, y: 14, class: "lbl" }, "elevation"));
  svg.appendChild(svgEl("line", { x1: X(0), y1: yDeck, x2: X(v.length), y2: yDeck, class: "deck" }));
  for (const sup of v.supports) {
    const x = X(sup.x);
    const g = svgEl("g", { class: `support ${sup.kind}`, "data-x": sup.x });
    if (sup.kind === "spring") {
      let d = `M ${x} ${yDeck + 2}`;
      for (let i = 0; i < 6; i++) d += ` L ${x + (i % 2 ? -5 : 5)} ${yDeck + 5 + i * 3}`;
      d += ` L ${x} ${yDeck + 24}`;
      g.appendChild(svgEl("path", { d, fill: "none" }));
      g.appendChild(svgEl("line", { x1: x - 8, y1: yDeck + 25, x2: x + 8, y2: yDeck + 25 }));
      g.appendChild(svgEl("text", { x: x + 7, y: yDeck + 18, class: "lbl small" }, `k = ${Number(sup.stiffness.toPrecision(3))} N/m`));
    } else if (sup.kind === "fixed") {
      g.appendChild(svgEl("rect", { x: x - 4, y: yDeck - 10, width: 8, height: 20 }));
    } else if (sup.kind === "file") {
      g.appendChild(svgEl("circle", { cx: x, cy: yDeck + 6, r: 4 }));
    } else {
      g.appendChild(svgEl("path", { d: `M ${x} ${yDeck + 1} L ${x - 7} ${yDeck + 13} L ${x + 7} ${yDeck + 13} Z` }));
    }
    g.appendChild(svgEl("title", {}, `${sup.kind} support at x = ${fmtLen(sup.x)} m`));
    svg.appendChild(g);
  }
  let x0 = 0;
  for (const L of v.spans) {
    svg.appendChild(svgEl("text", { x: X(x0 + L / 2), y: yDeck + 40, class: "lbl dim", "text-anchor": "middle" }, `${fmtLen(L)} m`));
    x0 += L;
  }
  for (const p of v.points) {
    const x = X(p.x);
    svg.appendChild(svgEl("path", { d: `M ${x} ${yDeck - 3} L ${x - 5} ${yDeck - 12} L ${x + 5} ${yDeck - 12} Z`, class: "point" }));
    svg.appendChild(svgEl("text", { x, y: yDeck - 16, class: "lbl small point-label", "text-anchor": "middle" },
      `x = ${fmtLen(p.x)} m (${fmtLen(p.position)} L)`));
  }
  // the points the Eurocode check reads: open diamonds on the deck
  for (const p of v.check_points || []) {
    const x = X(p.x);
    const mark = svgEl("path", { d: `M ${x} ${yDeck - 5} L ${x + 5} ${yDeck} L ${x} ${yDeck + 5} L ${x - 5} ${yDeck} Z`, class: "check-point" });
    mark.appendChild(svgEl("title", {}, `check reads x = ${fmtLen(p.x)} m (${fmtLen(p.position)} L)`));
    svg.appendChild(mark);
  }
  // plan: the deck axis at y = 0, eccentricities to scale (positive toward the top)
  const yAxis = 100 + halfShown * s;
  svg.appendChild(svgEl("text", { x: 4, y: 86, class: "lbl" }, hw ? `plan (half-width ${fmtLen(hw)} m)` : "plan (deck width not given)"));
  svg.appendChild(svgEl("rect", { x: X(0), y: yAxis - halfShown * s, width: v.length * s, height: planH,
    class: hw ? "plan" : "plan unknown" }));
  svg.appendChild(svgEl("line", { x1: X(0), y1: yAxis, x2: X(v.length), y2: yAxis, class: "axis" }));
  svg.appendChild(svgEl("text", { x: X(v.length) + 3, y: yAxis + 4, class: "lbl small" }, "axis"));
  const seen = new Map();
  for (const l of v.lines) {
    const y = yAxis - l.eccentricity * s;
    const n = seen.get(l.eccentricity) || 0;
    seen.set(l.eccentricity, n + 1);
    svg.appendChild(svgEl("line", { x1: X(0), y1: y, x2: X(v.length), y2: y, class: `track ${l.name.replace(/ /g, "-")}` }));
    svg.appendChild(svgEl("text", { x: X(0) + 4 + 150 * n, y: y - 3, class: "lbl small line-label" },
      `${l.name}: e = ${fmtLen(l.eccentricity)} m`));
  }
  for (const p of v.points) {
    for (const l of v.lines.filter((k) => k.name !== "second train").slice(-1)) {
      svg.appendChild(svgEl("circle", { cx: X(p.x), cy: yAxis - l.eccentricity * s, r: 3.5, class: "point" }));
    }
  }
  svg.appendChild(svgEl("text", { x: W - pad, y: H - 8, class: "lbl small", "text-anchor": "end" },
    `to scale: ${fmtLen(v.length)} m drawn ${Math.round(v.length * s)} px`));
  box.appendChild(svg);
}

function modeLabel(m) {
  return `${m.kind} ${m.number}: ${m.frequency.toFixed(2)} Hz`;
}

function drawModes(v) {
  const colors = seriesColors(v.modes.length);
  const traces = v.modes.map((m, i) => ({
    name: modeLabel(m) + (m.kind === "torsion" ? " (θ [rad])" : ""), x: v.x, y: v.shapes[i], mode: "lines",
    line: { color: colors[i], dash: m.kind === "torsion" ? "dash" : "solid" },
  }));
  if (v.nodes) {  // the rows of the modes file as read: the curves must pass through them
    v.nodes.shapes.forEach((col, i) => traces.push({ name: `file rows, ${modeLabel(v.modes[i])}`, x: v.nodes.x, y: col,
      mode: "markers", marker: { color: colors[i], size: 5 }, legendgroup: "file" }));
  }
  traces.push({ name: "supports", x: v.supports.map((s) => s.x), y: v.supports.map(() => 0), mode: "markers",
    marker: { symbol: "triangle-up", size: 10, color: "black" } });
  Plotly.newPlot("plot-modes", traces, {
    title: { text: `Mode shapes (${v.modes.length}): ${v.modes.map((m) => `${m.frequency.toFixed(2)} Hz`).join(", ")}` },
    xaxis: { title: { text: "position along the track x [m]" }, range: [0, v.length] },
    yaxis: { title: { text: "mode shape φ [-], torsion θ [rad]" } },
    margin: { t: 40, r: 10 }, legend: { orientation: "h", y: -0.25 },
  }, { responsive: true });
}

async function refreshView() {
  try {
    const v = await api("POST", "/api/case/view" + q({ uploads: state.uploadId }), caseToml());
    state.view = v;
    $("view-error").textContent = "";
    $("view-title").textContent = `${v.type}, ${fmtLen(v.length)} m, ${v.modes.length} mode${v.modes.length === 1 ? "" : "s"}`;
    drawDeck(v);
    drawModes(v);
  } catch (e) {
    $("view-error").textContent = "The drawing waits for a valid bridge: " + ((e.body && e.body.error) || e.message).replace(/^trainbridge: (error: )?/, "");
  }
}
