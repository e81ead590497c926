// quadface serve: the page. No build step, no outside downloads. It keeps at most one request
// set in flight: slider moves while a frame renders only mark the parameters dirty, and the
// newest parameters are sent when the frame arrives, so a drag never queues a backlog (the
// server also lets a session's newer render replace its waiting one: docs/serve.md).
"use strict";

const $ = (id) => document.getElementById(id);
const session = "page-" + Math.random().toString(36).slice(2, 10);
let expressions = null;
let inFlight = false;
let dirty = false;
let frameUrl = null;
let frames = 0;

// A number as the page shows it: fixed digits, and never "-0" (a value that rounds to zero is
// zero, whatever its sign before rounding).
function num(value, digits) {
  const text = Number(value).toFixed(digits);
  return /^-0(\.0*)?$/.test(text) ? text.slice(1) : text;
}

function setStatus(text, kind) {
  const line = $("status");
  line.textContent = text;
  line.className = kind || "";
}

function showError(message) {
  const box = $("error");
  if (message) {
    box.textContent = message;
    box.hidden = false;
  } else {
    box.textContent = "";
    box.hidden = true;
  }
}

async function getJson(url) {
  const res = await fetch(url);
  if (!res.ok) {
    throw new Error((await res.text()).trim() || res.status + " " + res.statusText);
  }
  return res.json();
}

function option(value, label, enabled) {
  const o = document.createElement("option");
  o.value = value;
  o.textContent = enabled ? label : label + " (no FDT)";
  o.disabled = !enabled;
  return o;
}

function fillExpressionPicker(select, withNone) {
  select.replaceChildren();
  if (withNone) {
    select.append(option("", "(none)", true));
  }
  const groups = [
    ["Expressions", expressions.expressions.map((e) => [e.name, e.name, e.available])],
    ["Whissell words (t = a_I / a_E)", expressions.words.map((w) =>
      [w.word, `${w.word} (${w.expression}, t×${num(w.t, 2)})`, w.available])],
    ["Plutchik blends", expressions.blends.map((b) =>
      [b.name, `${b.name} (${b.emotions.join(" + ")})`, b.available])],
  ];
  for (const [label, entries] of groups) {
    const group = document.createElement("optgroup");
    group.label = label;
    for (const [value, text, enabled] of entries) {
      group.append(option(value, text, enabled));
    }
    select.append(group);
  }
}

function describe(name) {
  if (!name) return "";
  const w = expressions.words.find((x) => x.word === name);
  if (w) return `Whissell: ${w.expression} at t × ${num(w.t, 3)} (activation ${w.activation})`;
  const b = expressions.blends.find((x) => x.name === name);
  if (b) return "Plutchik " + b.kind + " dyad: " +
    b.parts.map((p) => `${p.expression} at t × ${p.weight}`).join(" + ");
  return "";
}

// A slider and its text box show one value; typing lets any text through, so the server's
// answer to a bad value is what the user sees.
function linkRange(id) {
  const range = $(id);
  const text = $(id + "-value");
  range.addEventListener("input", () => { text.value = range.value; changed(); });
  text.addEventListener("input", () => {
    const v = Number(text.value);
    if (text.value.trim() !== "" && Number.isFinite(v)) range.value = String(v);
    changed();
  });
}

function query() {
  const q = new URLSearchParams();
  q.set("head", $("head").value);
  q.set("expr", $("expr").value);
  q.set("t", $("t-value").value.trim());
  if ($("expr2").value) {
    q.set("expr2", $("expr2").value);
    q.set("t2", $("t2-value").value.trim());
  }
  q.set("yaw", $("yaw-value").value.trim());
  q.set("path", document.querySelector("input[name=path]:checked").value);
  return q;
}

function label() {
  let s = `${$("expr").value}-t${num($("t-value").value, 2)}`;
  if ($("expr2").value) s += `+${$("expr2").value}-t${num($("t2-value").value, 2)}`;
  return s;
}

// A typed value as the status line shows it: a number with two digits, anything else quoted.
function typed(text) {
  const v = Number(text);
  return text.trim() !== "" && Number.isFinite(v) ? num(v, 2) : `"${text}"`;
}

// What the frame shows, in words: "smile at t = 1.50 with surprise at t₂ = 1.00, seen from 30° to
// the face's left, through the FAPs".
function sentence(q) {
  let s = `${q.get("expr")} at t = ${typed(q.get("t"))}`;
  if (q.get("expr2")) s += ` with ${q.get("expr2")} at t₂ = ${typed(q.get("t2"))}`;
  const yaw = Number(q.get("yaw"));
  if (Number.isFinite(yaw) && Math.abs(yaw) >= 0.5) {
    s += `, seen from ${num(Math.abs(yaw), 0)}° to the face's ${yaw > 0 ? "left" : "right"}`;
  }
  if (q.get("path") === "fap") s += ", through the FAPs";
  return s;
}

// A second expression starts at full weight (t₂ = 1): at 0 it would change nothing. While none
// is picked, t₂ means nothing and cannot be moved.
function secondChanged() {
  const on = $("expr2").value !== "";
  const wasOn = !$("t2").disabled;
  if (on && !wasOn) {
    $("t2").value = "1";
    $("t2-value").value = "1";
  }
  $("t2").disabled = !on;
  $("t2-value").disabled = !on;
  if (!on) $("t2-value").classList.remove("bad");
  changed();
}

function changed() {
  $("expr-hint").textContent = describe($("expr").value);
  $("expr2-hint").textContent = describe($("expr2").value);
  dirty = true;
  pump();
}

async function pump() {
  if (inFlight || !dirty) return;
  dirty = false;
  inFlight = true;
  const q = query();
  try {
    await update(q);
  } finally {
    inFlight = false;
    if (dirty) pump();
  }
}

let retryTimer = null;

async function update(q) {
  const render = new URLSearchParams(q);
  render.set("size", "512");
  render.set("session", session);
  const started = performance.now();
  setStatus(`Rendering ${sentence(q)}…`, "busy");
  let res, faps, check;
  try {
    [res, faps, check] = await Promise.all([
      fetch("/api/render?" + render),
      fetch("/api/faps?" + q),
      fetch("/api/check?" + q),
    ]);
  } catch (e) {
    setStatus("No answer from the server: is quadface serve still running? " +
      "Change a value to try again.", "failed");
    return;
  }
  if (res.status === 409) return; // a newer frame of this page is on its way
  if (res.status === 503) {
    // Other viewers' frames fill the server; this one is asked for again, not given up.
    const wait = Math.min(10, Math.max(1, Number(res.headers.get("Retry-After")) || 1));
    setStatus(`The server is busy with other frames; asking again in ${wait} s…`, "busy");
    clearTimeout(retryTimer);
    retryTimer = setTimeout(() => { dirty = true; pump(); }, wait * 1000);
    return;
  }
  try {
    for (const r of [res, faps, check]) {
      if (!r.ok) throw new Error((await r.text()).trim() || `${r.status} ${r.statusText}`);
    }
    const blob = await res.blob();
    const url = URL.createObjectURL(blob);
    await new Promise((resolve, reject) => {
      const img = $("frame");
      img.onload = resolve;
      img.onerror = () => reject(new Error("the frame could not be decoded"));
      img.src = url;
    });
    if (frameUrl) URL.revokeObjectURL(frameUrl);
    frameUrl = url;
    frames += 1;
    drawFaps(await faps.json());
    drawCheck(await check.json());
    $("dl-png").href = url;
    $("dl-png").download = label() + ".png";
    $("dl-fap").href = "/api/fap?" + q;
    $("dl-fap").download = label() + ".fap";
    $("dl-fdt").href = "/api/fdt?" + q;
    $("dl-fdt").download = label() + ".fdt.json";
    const total = performance.now() - started;
    const server = Number(res.headers.get("X-Quadface-Total-Ms"));
    const took = total < 1000 ? `${num(total, 0)} ms` : `${num(total / 1000, 1)} s`;
    setStatus(`Showing ${sentence(q)}. This frame took ${took}` +
      (Number.isFinite(server) ? ` (${num(server, 0)} ms of it drawing on the server).` : "."));
    showError("");
    for (const id of ["t", "t2", "yaw"]) $(id + "-value").classList.remove("bad");
    // Last, so that a frame number seen from outside means the whole page shows that frame
    // (bars, checks, cleared error), not just the image.
    $("frame").dataset.frame = String(frames);
    $("frame").dataset.query = q.toString();
  } catch (e) {
    const m = /^(t2|t|yaw):/.exec(e.message);
    if (m) $(m[1] + "-value").classList.add("bad");
    showError("Not accepted: " + e.message);
    setStatus(m ? `Not rendered: the ${m[1] === "t2" ? "t₂" : m[1]} value marked in red was ` +
      "refused (see above); the last good frame stays." :
      "Not rendered (see the message above); the last good frame stays.", "failed");
  }
}

// Each FAP on its own fixed scale: its range over t, t₂ ∈ [0, 2] for the expressions picked
// (from the server), so a bar grows as t grows and its length compares across frames.
function drawFaps(doc) {
  const box = $("faps");
  box.replaceChildren();
  const list = doc.faps;
  $("fap-count").textContent = `(${list.length} FAPs, standard units)`;
  $("fap-scale").textContent = "Each bar on its FAP's own scale: the range these expressions " +
    "give it over t, t₂ from 0 to 2.";
  for (const f of list) {
    const [lo, hi] = f.range || [Math.min(0, f.value), Math.max(0, f.value)];
    // Under half a unit over the whole range, the FAP does not move for these expressions (a
    // .fap stream writes it as 0): no bar, rather than rounding noise blown up to full length.
    const span = hi - lo >= 0.5 ? hi - lo : 0;
    const at = (v) => (span > 0 ? (100 * (v - lo)) / span : 50);
    const row = document.createElement("div");
    row.className = "bar-row";
    row.title = `FAP ${f.number} ${f.name}: ${num(f.value, 1)} ${f.unit} ` +
      `(range ${num(lo, 0)} to ${num(hi, 0)})`;
    const name = document.createElement("span");
    name.className = "bar-name";
    name.textContent = `${f.number} ${f.name}`;
    const track = document.createElement("span");
    track.className = "bar-track";
    const zero = document.createElement("span");
    zero.className = "zero";
    zero.style.left = `${at(0)}%`;
    const bar = document.createElement("span");
    bar.className = f.value < 0 ? "bar neg" : "bar";
    bar.style.left = `${Math.min(at(0), at(f.value))}%`;
    bar.style.width = `${Math.abs(at(f.value) - at(0))}%`;
    track.append(bar, zero);
    const value = document.createElement("span");
    value.className = "bar-value";
    value.textContent = num(f.value, 0);
    row.append(name, track, value);
    box.append(row);
  }
}

function drawCheck(doc) {
  const box = $("check");
  box.replaceChildren();
  if (doc.checks.length === 0) {
    box.textContent = "No AU rules apply (neutral, or no expression of the six).";
    return;
  }
  for (const c of doc.checks) {
    const h = document.createElement("p");
    const name = document.createElement("b");
    name.textContent = c.expression;
    const verdict = document.createElement("span");
    verdict.className = c.passed ? "pass" : "fail";
    verdict.textContent = c.passed ? "all rules pass" : "a rule fails";
    h.append(name, ` (weight ${num(c.weight, 2)}): `, verdict);
    const table = document.createElement("table");
    table.innerHTML = "<tr><th>AU</th><th>rule</th><th>displacement</th><th></th></tr>";
    for (const r of c.rules) {
      const tr = document.createElement("tr");
      const cells = [`AU${r.au}`, r.rule, num(r.displacement, 4), r.status];
      cells.forEach((text, i) => {
        const td = document.createElement("td");
        td.textContent = text;
        if (i === 2) td.className = "num";
        if (i === 3) {
          td.className = r.status;
          if (r.waived_by_au) td.title = `AU${r.waived_by_au} holds: ${r.waiver_reason}`;
        }
        tr.append(td);
      });
      table.append(tr);
    }
    box.append(h, table);
    if (c.unchecked_aus.length) {
      const p = document.createElement("p");
      p.className = "hint";
      p.textContent = "AUs without a Fig. 3 rule: " + c.unchecked_aus.map((a) => "AU" + a).join(", ");
      box.append(p);
    }
  }
}

async function start() {
  try {
    const [heads, exprs] = await Promise.all([getJson("/api/heads"), getJson("/api/expressions")]);
    expressions = exprs;
    for (const h of heads.heads) {
      $("head").append(option(h.name, `${h.name} (${h.vertices} vertices)`, true));
    }
    $("head").value = heads.default;
    fillExpressionPicker($("expr"), false);
    fillExpressionPicker($("expr2"), true);
    const firstWithFdt = exprs.expressions.find((e) => e.available && e.name !== "neutral");
    const wanted = new URLSearchParams(location.search).get("expr");
    $("expr").value = wanted || (firstWithFdt ? firstWithFdt.name : "neutral");
    for (const id of ["t", "t2", "yaw"]) linkRange(id);
    for (const id of ["head", "expr"]) $(id).addEventListener("change", changed);
    $("expr2").addEventListener("change", secondChanged);
    for (const r of document.querySelectorAll("input[name=path]")) {
      r.addEventListener("change", changed);
    }
    document.body.dataset.ready = "1";
    changed();
  } catch (e) {
    showError("The page could not start: " + e.message);
    setStatus("Not ready: the server's heads or expressions could not be read.", "failed");
  }
}

start();
