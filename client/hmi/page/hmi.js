// The FRIEND II HMI page: plain JavaScript, no build step. It talks only to
// the hmi server's JSON API (client/hmi/hmi_server.hpp); every failure is shown
// in words in #error, never as a blank screen.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

const state = {
  frame: null,           // {id, width, height} of the image on screen
  cursor: null,          // {x, y} in image pixels
  pending: null,         // AbortController of the click being answered
  latencies: [],         // ms from a click (or Enter) to its result drawn
  live: false,
};
window.hmi = state;      // the browser tests read the latencies here

// ---- errors and the API --------------------------------------------------------

function showError(text) {
  $("error").textContent = text;
  $("error").hidden = false;
  document.body.dataset.state = "error";
}
function clearError() { $("error").hidden = true; $("error").textContent = ""; }

/// The reason in a failed answer, in words, whatever the server sent.
async function reasonOf(response) {
  try {
    const body = await response.json();
    if (body && body.error) return body.error;
  } catch (_) { /* not JSON */ }
  return `the HMI server answered ${response.status} ${response.statusText}`;
}

async function api(path, options = {}) {
  let response;
  try {
    response = await fetch(path, options);
  } catch (e) {
    if (e.name === "AbortError") throw e;
    throw new Error("the HMI server cannot be reached (is friend-vision hmi still running?)");
  }
  if (!response.ok) throw new Error(await reasonOf(response));
  return response;
}
const postJson = (path, body, signal) =>
  api(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), signal });

// ---- drawing helpers ---------------------------------------------------------------

function svgElement(name, attributes, parent) {
  const element = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attributes)) element.setAttribute(k, v);
  if (parent) parent.appendChild(element);
  return element;
}
/// A display colour for a hue interval [lo, hi] (hue units of 2 degrees; lo > hi wraps).
function hueColour([lo, hi]) {
  const width = (hi - lo + 180) % 180;
  return `hsl(${((lo + width / 2) % 180) * 2}, 95%, 38%)`;
}
function clearLayer(id) {
  const old = document.getElementById(id);
  if (old) old.remove();
  return svgElement("g", { id }, $("overlay"));
}

// ---- the image -----------------------------------------------------------------------

async function loadFrame() {
  const response = await api("/api/frame");
  const blob = await response.blob();
  const frame = {
    id: Number(response.headers.get("X-Frame-Id")),
    width: Number(response.headers.get("X-Frame-Width")),
    height: Number(response.headers.get("X-Frame-Height")),
  };
  const img = $("frame");
  const url = URL.createObjectURL(blob);
  await new Promise((resolve, reject) => {
    img.onload = resolve;
    img.onerror = () => reject(new Error("the image the camera sent cannot be shown"));
    img.src = url;
  });
  if (img.dataset.url) URL.revokeObjectURL(img.dataset.url);
  img.dataset.url = url;
  state.frame = frame;
  $("no-image").hidden = true;
  $("overlay").setAttribute("viewBox", `0 0 ${frame.width} ${frame.height}`);
  $("frame-info").textContent = `image ${frame.id}, ${frame.width} x ${frame.height}`;
  document.body.dataset.frame = String(frame.id);
  if (!state.cursor) state.cursor = { x: Math.round(frame.width / 2), y: Math.round(frame.height / 2) };
  drawCursor();
  document.dispatchEvent(new CustomEvent("hmi:frame", { detail: frame }));
}

async function refresh() {
  try {
    clearResult();
    await loadFrame();
    clearError();
    document.body.dataset.state = "idle";
  } catch (e) {
    showError(`No image: ${e.message}`);
  }
}

/// Live: a new image as soon as the last one is shown, while the page is visible.
async function liveLoop() {
  while (state.live && document.visibilityState === "visible") {
    try {
      await loadFrame();
      clearError();
    } catch (e) {
      showError(`No live image: ${e.message}`);
      setLive(false);
    }
  }
}
function setLive(on) {
  state.live = on;
  $("live").checked = on;
  if (on) { clearResult(); liveLoop(); }
}

// ---- the cursor and the selection ---------------------------------------------------------

function drawCursor() {
  const layer = clearLayer("overlay-cursor");
  if (!state.cursor || !state.frame) return;
  const { x, y } = state.cursor;
  const r = Math.max(8, Math.round(state.frame.width / 60));
  for (const [stroke, width] of [["#000", 6], ["#ffbf00", 3]]) {
    svgElement("circle", { cx: x, cy: y, r, fill: "none", stroke, "stroke-width": width }, layer);
    svgElement("path", { d: `M${x - 2 * r},${y}h${r}M${x + r},${y}h${r}M${x},${y - 2 * r}v${r}M${x},${y + r}v${r}`,
                         stroke, "stroke-width": width }, layer);
  }
  $("cursor-info").textContent = `Cursor at ${x}, ${y}.`;
}

function moveCursor(dx, dy) {
  if (!state.frame) return;
  const c = state.cursor;
  c.x = Math.min(state.frame.width - 1, Math.max(0, c.x + dx));
  c.y = Math.min(state.frame.height - 1, Math.max(0, c.y + dy));
  drawCursor();
}

function cancel() {
  if (state.pending) state.pending.abort();
  state.pending = null;
  clearResult();
  $("answer").textContent = "Cancelled.";
  document.body.dataset.state = "idle";
}

function clearResult() {
  clearLayer("overlay-result");
  $("details").hidden = true;
  $("plot-figure").hidden = true;
}

async function select(x, y) {
  if (!state.frame) { showError("No image on screen yet: take a new image first."); return; }
  const started = performance.now();
  if (state.live) setLive(false);  // the result stays on the image it was found in
  if (state.pending) state.pending.abort();
  const controller = new AbortController();
  state.pending = controller;
  state.cursor = { x, y };
  drawCursor();
  clearResult();
  document.body.dataset.state = "busy";
  $("answer").textContent = `Looking at ${x}, ${y}...`;
  try {
    const response = await postJson("/api/click", { frame: state.frame.id, x, y }, controller.signal);
    const result = await response.json();
    if (controller.signal.aborted) return;
    drawResult(result);
    clearError();
    requestAnimationFrame(() => {  // drawn: the next paint shows it
      const ms = performance.now() - started;
      state.latencies.push(ms);
      $("d-latency").textContent = `${Math.round(ms)} ms (the server ${Math.round(result.server_ms)} ms)`;
      document.body.dataset.state = "result";
    });
  } catch (e) {
    if (e.name === "AbortError") return;
    $("answer").textContent = "No answer.";
    showError(`The object at ${x}, ${y} could not be looked at: ${e.message}`);
    if (/left the camera's ring/.test(e.message)) loadFrame().catch(() => {});
  } finally {
    if (state.pending === controller) state.pending = null;
  }
}

// ---- the result ------------------------------------------------------------------------------

function drawResult(result) {
  const layer = clearLayer("overlay-result");
  const roi = result.roi;
  const w = state.frame.width;
  svgElement("rect", { x: roi.x, y: roi.y, width: roi.width, height: roi.height, fill: "none",
                       stroke: "#ff9900", "stroke-width": Math.max(2, w / 400), "stroke-dasharray": "8 6",
                       id: "result-roi" }, layer);
  result.objects.forEach((o, k) => {
    const chosen = k === result.chosen;
    const colour = hueColour(o.interval);
    const width = (chosen ? 4 : 2) * Math.max(1, w / 640);
    for (const outline of o.outline)
      svgElement("polygon", { points: outline.map((p) => p.join(",")).join(" "), fill: "none", stroke: colour,
                              "stroke-width": width, class: "outline" }, layer);
    if (o.box) {  // every object's box; the chosen one's label (the others' would cover it)
      svgElement("rect", { x: o.box.x, y: o.box.y, width: o.box.width, height: o.box.height, fill: "none",
                           stroke: colour, "stroke-width": width / 2, class: "box" }, layer);
      if (!chosen) return;
      const size = Math.max(14, w / 45);
      const text = svgElement("text", { x: o.box.x, y: Math.max(size, o.box.y - 6), "font-size": size,
                                        "font-weight": chosen ? 700 : 400, fill: "#000", stroke: "#fff",
                                        "stroke-width": size / 5, "paint-order": "stroke", class: "label" }, layer);
      text.textContent = o.label;
    }
  });
  $("answer").textContent = result.chosen < 0 ? "Nothing found there." : capitalised(result.answer) + ".";
  showDetails(result);
  drawPlot(result);
}

const capitalised = (s) => s.charAt(0).toUpperCase() + s.slice(1);

function showDetails(result) {
  const o = result.objects[result.chosen];
  if (!o) return;
  const cm = (v) => `${v.toFixed(1)} cm`;
  $("d-colour").textContent = o.color;
  $("d-class").textContent = o.class || "no known class";
  $("d-interval").textContent = `[${o.interval[0]}, ${o.interval[1]}] (increment ${o.increment}, I = ${o.uncertainty.toFixed(3)})`;
  $("d-height").textContent = o.metric ? cm(o.metric.height_cm) : "not measured (no stereo match)";
  $("d-width").textContent = o.metric ? cm(o.metric.width_cm) : "not measured";
  $("d-distance").textContent = o.metric ? `${o.metric.position_m[2].toFixed(2)} m` : "not measured";
  const r = result.roi;
  $("d-roi").textContent = `${r.width} x ${r.height} at ${r.x}, ${r.y} (${result.iterations} segmentations)`;
  $("d-latency").textContent = "";
  $("details").hidden = false;
}

/// I(i) and n(i) against the increment, the paper's Figure 5 (as `segment --report` draws it).
function drawPlot(result) {
  const seg = result.segmentation;
  const samples = seg.characteristic;
  const plot = $("plot");
  plot.replaceChildren();
  if (!samples.length) return;
  const W = 640, H = 280, area = { x: 56, y: 24, w: 528, h: 200 };
  plot.setAttribute("viewBox", `0 0 ${W} ${H}`);
  const maxI = Math.max(0.1, ...samples.map((s) => s.uncertainty));
  const maxN = Math.max(1, ...samples.map((s) => s.segmented));
  const last = samples.length - 1;
  const x = (i) => area.x + (last ? (i * area.w) / last : 0);
  const yI = (v) => area.y + area.h - (v / maxI) * area.h;
  const yN = (n) => area.y + area.h - (n / maxN) * area.h;
  svgElement("rect", { x: area.x, y: area.y, width: area.w, height: area.h, fill: "none", stroke: "#888" }, plot);
  const line = (y, key) => samples.map((s, i) => `${i ? "L" : "M"}${x(i).toFixed(1)},${y(s[key]).toFixed(1)}`).join("");
  svgElement("path", { d: line(yN, "segmented"), fill: "none", stroke: "#888", "stroke-width": 1.5, id: "plot-n" }, plot);
  svgElement("path", { d: line(yI, "uncertainty"), fill: "none", stroke: "#111", "stroke-width": 2.5, id: "plot-i" }, plot);
  result.objects.forEach((o) => {
    svgElement("circle", { cx: x(o.increment), cy: yI(o.uncertainty), r: 7, fill: hueColour(o.interval),
                           stroke: "#000", "stroke-width": 1.5 }, plot);
  });
  const text = (s, attributes) => { svgElement("text", { "font-size": 14, fill: "#111", ...attributes }, plot).textContent = s; };
  for (let i = 0; i <= last; i += 20) text(String(i), { x: x(i) - 8, y: area.y + area.h + 18 });
  text(`I max ${maxI.toFixed(2)}`, { x: 4, y: 16 });
  text(`n max ${maxN}`, { x: W - 120, y: 16, fill: "#555" });
  text(`threshold increment i (interval [i, i+${seg.width}])`, { x: area.x, y: H - 8 });
  const minima = result.objects.map((o) => `${o.color} at i = ${o.increment}`).join(", ");
  plot.setAttribute("aria-label", `Characteristic over ${samples.length} increments; minima kept: ${minima || "none"}.`);
  $("plot-figure").hidden = false;
}

// ---- scenario phases ------------------------------------------------------------------------

async function loadScenarios() {
  const { scenarios, containers, classes } = await (await api("/api/scenarios")).json();
  const buttons = $("phase-buttons");
  buttons.replaceChildren();
  for (const s of scenarios)
    for (const p of s.phases) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = `${s.name}: ${p.name}`;
      b.title = p.question;
      b.setAttribute("aria-description", p.question);
      b.dataset.scenario = s.name;
      b.dataset.phase = p.name;
      b.addEventListener("click", () => runPhase(s.name, p.name));
      buttons.appendChild(b);
    }
  fillSelect($("ask-class"), classes);
  fillSelect($("ask-container"), containers);
}

function fillSelect(select, values) {
  select.replaceChildren(...[...new Set(values)].map((v) => new Option(v, v)));
}

function addEvent(text, kind) {
  const li = document.createElement("li");
  li.textContent = text;
  if (kind) li.className = kind;
  $("events").appendChild(li);
  li.scrollIntoView({ block: "nearest" });
}

/// Each server-sent event as it arrives (the answer of a POST, read as a stream).
async function readEvents(response, onEvent) {
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      const name = (block.match(/^event: (.*)$/m) || [])[1];
      const data = (block.match(/^data: (.*)$/m) || [])[1];
      if (name && data) onEvent(name, JSON.parse(data));
    }
  }
}

async function runPhase(scenario, phase) {
  const buttons = [...$("phase-buttons").querySelectorAll("button")];
  buttons.forEach((b) => (b.disabled = true));
  $("events").replaceChildren();
  $("run-answer").textContent = `Running ${scenario}: ${phase}...`;
  document.body.dataset.run = "running";
  try {
    const response = await postJson("/api/run", { scenario, phase });
    await readEvents(response, (name, data) => {
      if (name === "phase") addEvent(`${data.scenario} / ${data.phase}: ${data.question}`);
      else if (name === "event") addEvent(`${data.operation} ${data.kind}: ${data.detail}`, data.kind);
      else if (name === "answer") {
        $("run-answer").textContent = data.succeeded ? `${capitalised(data.answer)}.`
                                                     : `The ${phase} phase failed: ${data.answer || "see the events"}.`;
        if (!data.succeeded) showError(`${scenario} / ${phase} failed: ${data.answer || "see the events"}`);
        else clearError();
      } else if (name === "error") {
        $("run-answer").textContent = `The ${phase} phase stopped: ${data.error}`;
        showError(`${scenario} / ${phase} stopped: ${data.error}`);
      }
    });
  } catch (e) {
    $("run-answer").textContent = "";
    showError(`${scenario} / ${phase}: ${e.message}`);
  } finally {
    buttons.forEach((b) => (b.disabled = false));
    document.dispatchEvent(new CustomEvent("hmi:world-changed"));  // the scene view reloads
    document.body.dataset.run = "done";
  }
}

// ---- the World Model -----------------------------------------------------------------------

async function ask(event) {
  event.preventDefault();
  const cls = $("ask-class").value, container = $("ask-container").value;
  $("ask-answer").textContent = "Asking...";
  try {
    const query = new URLSearchParams({ class: cls, container });
    const result = await (await api(`/api/ask?${query}`)).json();
    $("ask-answer").textContent = result.answer;
    clearError();
  } catch (e) {
    $("ask-answer").textContent = "";
    showError(`Cannot ask the World Model: ${e.message}`);
  }
}

async function showWorld() {
  const view = $("world-view");
  try {
    const { containers } = await (await api("/api/world")).json();
    view.replaceChildren();
    for (const c of containers) {
      const table = document.createElement("table");
      table.createCaption().textContent = `In the ${c.container}: ${c.objects.length ? "" : "nothing seen yet"}`;
      if (c.objects.length) {
        const head = table.createTHead().insertRow();
        for (const h of ["Object", "Interval", "Height", "Seen"]) {
          const th = document.createElement("th");
          th.scope = "col";
          th.textContent = h;
          head.appendChild(th);
        }
        const body = table.createTBody();
        for (const o of c.objects) {
          const row = body.insertRow();
          row.insertCell().textContent = `${o.color} ${o.class || "object"}`;
          row.insertCell().textContent = `[${o.interval[0]}, ${o.interval[1]}]`;
          row.insertCell().textContent = o.height_cm !== undefined ? `${o.height_cm.toFixed(1)} cm` : "not measured";
          row.insertCell().textContent = `${Math.round(o.age_s)} s ago`;
        }
      }
      view.appendChild(table);
    }
    clearError();
  } catch (e) {
    showError(`Cannot read the World Model: ${e.message}`);
  }
}

// ---- input ---------------------------------------------------------------------------------------

function pixelOf(event) {
  const box = $("frame").getBoundingClientRect();
  return {
    x: Math.min(state.frame.width - 1, Math.max(0, Math.floor(((event.clientX - box.left) * state.frame.width) / box.width))),
    y: Math.min(state.frame.height - 1, Math.max(0, Math.floor(((event.clientY - box.top) * state.frame.height) / box.height))),
  };
}

function onKey(event) {
  const step = event.shiftKey ? 40 : 8;
  const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
  if (moves[event.key]) moveCursor(...moves[event.key]);
  else if (event.key === "Enter" || event.key === " ") { if (state.cursor) select(state.cursor.x, state.cursor.y); }
  else if (event.key === "Escape") cancel();
  else return;
  event.preventDefault();
}

function start() {
  $("refresh").addEventListener("click", refresh);
  $("live").addEventListener("change", (e) => setLive(e.target.checked));
  document.addEventListener("visibilitychange", () => { if (state.live) liveLoop(); });
  $("view").addEventListener("click", (e) => { if (state.frame) { const p = pixelOf(e); select(p.x, p.y); } });
  $("view").addEventListener("keydown", onKey);
  $("ask-form").addEventListener("submit", ask);
  $("world-refresh").addEventListener("click", showWorld);
  loadScenarios().catch((e) => showError(`The tasks cannot be listed: ${e.message}`));
  refresh();
}

start();
