// fewlines edit: the page. It holds the options record and the guides as
// the server sent them, sends the whole record on every change (at most one
// request in flight; the latest state wins), and shows the SVG it gets back.
// Every request carries the session's token; nothing is fetched from
// anywhere but this server.
"use strict";

const TOKEN = new URLSearchParams(location.search).get("token") || "";
const SVG_NS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

const app = {
  state: null, // from /api/state
  options: null, // the options record being edited
  output: null, // the output settings record
  guides: [], // [[[x, y], ...], ...] in canvas pixels
  history: [], // earlier guide lists, for undo
  tool: "pen",
  draft: null, // the curve being drawn
  inFlight: false,
  pending: null, // the change waiting for the one in flight
  changes: 0, // answers received
};
window.fewlines = app;

function api(path) {
  return path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(TOKEN);
}

function showError(text) {
  const e = $("error");
  e.textContent = text;
  e.hidden = !text;
}

// ---- requests ----

function send(withGuides) {
  const body = { options: app.options, output: app.output };
  if (withGuides) body.guides = app.guides;
  if (app.inFlight) {
    // Keep the guides if any queued change carried them.
    const keep = app.pending && app.pending.guides !== undefined;
    app.pending = body;
    if (keep && !withGuides) app.pending.guides = app.guides;
    return;
  }
  post(body);
}

async function post(body) {
  app.inFlight = true;
  $("status").dataset.busy = "1";
  try {
    const r = await fetch(api("/api/change"), {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body),
    });
    const text = await r.text();
    if (!r.ok) {
      showError(text);
    } else {
      showError("");
      // A line of JSON, then the SVG as it is.
      const nl = text.indexOf("\n");
      const answer = JSON.parse(text.slice(0, nl));
      answer.svg = text.slice(nl + 1);
      // The server settles guides to what the SVG stores; keep its copy.
      if (body.guides !== undefined && !app.pending) app.guides = answer.guides;
      show(answer);
    }
  } catch (e) {
    showError("the editor's server is not answering (" + e + ")");
  } finally {
    app.inFlight = false;
    const next = app.pending;
    app.pending = null;
    if (next) {
      post(next);
    } else {
      $("status").dataset.busy = "0";
    }
  }
}

function show(answer) {
  const doc = new DOMParser().parseFromString(answer.svg, "image/svg+xml");
  const svg = doc.documentElement;
  svg.removeAttribute("width");
  svg.removeAttribute("height");
  svg.setAttribute("preserveAspectRatio", "none");
  const holder = $("drawing");
  holder.replaceChildren(document.importNode(svg, true));
  const drawn = holder.querySelectorAll('[id="layer-lines"] path').length;
  app.changes += 1;
  const s = $("status");
  s.dataset.paths = String(drawn);
  s.dataset.changes = String(app.changes);
  s.dataset.ms = answer.ms.toFixed(1);
  let runs = "";
  if (answer.runs) {
    const r = answer.runs;
    runs = ` · runs ${r.fields}/${r.ridges}/${r.linking}/${r.cut}/${r.strokes}`;
  }
  s.textContent = `${answer.paths} strokes · ${answer.ms.toFixed(0)} ms${runs}`;
  $("command").value = answer.command;
  drawGuides();
  if (app.state.kind === "mesh" && $("show-source").checked) refreshSource();
}

function refreshSource() {
  $("source").src = api("/api/source") + "&v=" + app.changes;
}

// ---- controls, built from the server's table and the options record ----

function fmt(v) {
  return typeof v === "number" ? String(Math.round(v * 1000) / 1000) : String(v);
}

function slider(w, value, oninput) {
  const input = document.createElement("input");
  input.type = "range";
  input.min = w.min;
  input.max = w.max;
  input.step = w.step;
  input.value = value;
  input.addEventListener("input", () => oninput(parseFloat(input.value)));
  return input;
}

function buildControl(c) {
  const box = document.createElement("div");
  box.className = "control";
  box.dataset.key = c.key;
  const label = document.createElement("div");
  label.className = "label";
  const name = document.createElement("span");
  name.textContent = c.label;
  const value = document.createElement("span");
  value.className = "value";
  label.append(name, value);
  box.append(label);
  const w = c.widget;
  // A set shows its choices itself.
  value.hidden = w.type === "set";
  const o = app.options;
  const changed = () => {
    value.textContent = Array.isArray(o[c.key])
      ? o[c.key].map(fmt).join(", ")
      : o[c.key] === undefined || o[c.key] === null
        ? "off"
        : fmt(o[c.key]);
    send(false);
  };
  switch (w.type) {
    case "range":
      box.append(slider(w, o[c.key], (v) => { o[c.key] = v; changed(); }));
      break;
    case "pair":
      for (const i of [0, 1]) {
        box.append(slider(w, o[c.key][i], (v) => { o[c.key][i] = v; changed(); }));
      }
      break;
    case "percent": {
      const start = String(o[c.key]).endsWith("%") ? parseFloat(o[c.key]) : w.max;
      box.append(slider(w, start, (v) => { o[c.key] = fmt(v) + "%"; changed(); }));
      break;
    }
    case "optional": {
      const on = document.createElement("input");
      on.type = "checkbox";
      on.checked = o[c.key] !== undefined && o[c.key] !== null;
      const s = slider(w, on.checked ? o[c.key] : o["large-kernel"] || w.min, (v) => {
        on.checked = true;
        o[c.key] = v;
        changed();
      });
      on.addEventListener("change", () => {
        if (on.checked) o[c.key] = parseFloat(s.value);
        else delete o[c.key];
        changed();
      });
      const row = document.createElement("div");
      row.className = "row";
      row.append(on, s);
      box.append(row);
      break;
    }
    case "flag": {
      const on = document.createElement("input");
      on.type = "checkbox";
      on.checked = !!o[c.key];
      on.addEventListener("change", () => { o[c.key] = on.checked; changed(); });
      label.prepend(on);
      break;
    }
    case "choice": {
      const sel = document.createElement("select");
      for (const ch of w.choices) sel.add(new Option(ch, ch, false, ch === o[c.key]));
      sel.addEventListener("change", () => { o[c.key] = sel.value; changed(); });
      box.append(sel);
      break;
    }
    case "set": {
      const set = document.createElement("div");
      set.className = "set";
      for (const ch of w.choices) {
        const l = document.createElement("label");
        const on = document.createElement("input");
        on.type = "checkbox";
        on.checked = o[c.key].includes(ch);
        on.addEventListener("change", () => {
          o[c.key] = w.choices.filter((k, i) => set.querySelectorAll("input")[i].checked);
          changed();
        });
        l.append(on, ch);
        set.append(l);
      }
      box.append(set);
      break;
    }
  }
  value.textContent = Array.isArray(o[c.key])
    ? o[c.key].map(fmt).join(", ")
    : o[c.key] === undefined ? "off" : fmt(o[c.key]);
  return box;
}

function buildControls() {
  const holder = $("controls");
  holder.replaceChildren(...app.state.controls.map(buildControl));
  const style = $("style");
  for (const ch of app.state.style.widget.choices) {
    style.add(new Option(ch, ch, false, ch === app.output.style));
  }
  if (![...style.options].some((op) => op.value === app.output.style)) {
    style.add(new Option(app.output.style, app.output.style, true, true));
  }
  style.addEventListener("change", () => { app.output.style = style.value; send(false); });
  // The page size of the exports (PDF paper, SVG size); the preview stays
  // on the canvas's grid.
  const page = $("page");
  if (app.output.page && ![...page.options].some((op) => op.value === app.output.page)) {
    page.add(new Option(app.output.page, app.output.page));
  }
  page.value = app.output.page || "";
  page.addEventListener("change", () => {
    if (page.value) {
      app.output.page = page.value;
      delete app.output.width;
    } else {
      delete app.output.page;
    }
    send(false);
  });
}

// ---- the canvas: guides, pointer tools, orbiting ----

function toCanvas(ev) {
  const overlay = $("overlay");
  const pt = overlay.createSVGPoint();
  pt.x = ev.clientX;
  pt.y = ev.clientY;
  const p = pt.matrixTransform(overlay.getScreenCTM().inverse());
  return [Math.round(p.x * 100) / 100, Math.round(p.y * 100) / 100];
}

function pathOf(points) {
  return points.map((p, i) => (i ? "L" : "M") + p[0] + " " + p[1]).join(" ");
}

function guideRadius() {
  const r = app.options["guide-radius"];
  return r === undefined || r === null ? app.options["large-kernel"] : r;
}

function drawGuides() {
  const overlay = $("overlay");
  if (app.state.kind !== "image") return;
  const parts = [];
  const radius = guideRadius();
  for (const g of app.guides) {
    const d = pathOf(g);
    const band = document.createElementNS(SVG_NS, "path");
    band.setAttribute("class", "band");
    band.setAttribute("d", d);
    band.setAttribute("stroke-width", 2 * radius);
    const line = document.createElementNS(SVG_NS, "path");
    line.setAttribute("class", "guide");
    line.setAttribute("d", d);
    line.setAttribute("stroke-width", 1.5);
    parts.push(band, line);
  }
  if (app.draft && app.draft.length) {
    const line = document.createElementNS(SVG_NS, "path");
    line.setAttribute("class", "draft");
    line.setAttribute("d", pathOf(app.draft));
    line.setAttribute("stroke-width", 1.5);
    parts.push(line);
  }
  overlay.replaceChildren(...parts);
}

function commitGuides(next) {
  app.history.push(app.guides);
  app.guides = next;
  drawGuides();
  send(true);
}

function finishDraft() {
  const d = app.draft;
  app.draft = null;
  if (d && d.length > 1) commitGuides([...app.guides, d]);
  else drawGuides();
}

function distToSegment(p, a, b) {
  const [dx, dy] = [b[0] - a[0], b[1] - a[1]];
  const l2 = dx * dx + dy * dy;
  let t = l2 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  t = Math.max(0, Math.min(1, t));
  return Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

function erase(p) {
  const reach = Math.max(4, guideRadius() / 2);
  const keep = app.guides.filter(
    (g) => !g.some((q, i) => i > 0 && distToSegment(p, g[i - 1], q) <= reach),
  );
  if (keep.length !== app.guides.length) commitGuides(keep);
}

function setupImageTools() {
  $("tools").hidden = false;
  const overlay = $("overlay");
  for (const b of document.querySelectorAll(".tool")) {
    b.addEventListener("click", () => setTool(b.dataset.tool));
  }
  $("undo").addEventListener("click", undo);
  $("clear").addEventListener("click", () => app.guides.length && commitGuides([]));
  overlay.addEventListener("pointerdown", (ev) => {
    ev.preventDefault();
    const p = toCanvas(ev);
    if (app.tool === "pen") {
      overlay.setPointerCapture(ev.pointerId);
      app.draft = [p];
    } else if (app.tool === "polyline") {
      app.draft = app.draft || [];
      app.draft.push(p);
      drawGuides();
    } else {
      overlay.setPointerCapture(ev.pointerId);
      app.erasing = true;
      erase(p);
    }
  });
  overlay.addEventListener("pointermove", (ev) => {
    const p = toCanvas(ev);
    if (app.tool === "pen" && app.draft) {
      const last = app.draft[app.draft.length - 1];
      if (Math.hypot(p[0] - last[0], p[1] - last[1]) >= 1) {
        app.draft.push(p);
        drawGuides();
      }
    } else if (app.tool === "eraser" && app.erasing) {
      erase(p);
    }
  });
  const up = () => {
    if (app.tool === "pen" && app.draft) finishDraft();
    app.erasing = false;
  };
  overlay.addEventListener("pointerup", up);
  overlay.addEventListener("pointercancel", up);
  overlay.addEventListener("dblclick", () => app.tool === "polyline" && finishDraft());
  document.addEventListener("keydown", (ev) => {
    if (ev.target.tagName === "TEXTAREA" || ev.target.tagName === "SELECT") return;
    if ((ev.ctrlKey || ev.metaKey) && ev.key === "z") { ev.preventDefault(); undo(); }
    else if (ev.key === "Enter") finishDraft();
    else if (ev.key === "Escape") { app.draft = null; drawGuides(); }
    else if (ev.key === "p") setTool("pen");
    else if (ev.key === "l") setTool("polyline");
    else if (ev.key === "e") setTool("eraser");
  });
}

function setTool(tool) {
  if (app.tool === "polyline" && tool !== "polyline") finishDraft();
  app.tool = tool;
  for (const b of document.querySelectorAll(".tool")) {
    b.classList.toggle("active", b.dataset.tool === tool);
  }
  $("overlay").classList.toggle("eraser", tool === "eraser");
}

function undo() {
  if (!app.history.length) return;
  app.guides = app.history.pop();
  drawGuides();
  send(true);
}

function setupOrbit() {
  const overlay = $("overlay");
  overlay.classList.add("orbit");
  let last = null;
  const o = app.options;
  const sync = () => {
    for (const box of document.querySelectorAll(".control")) {
      const key = box.dataset.key;
      if (key !== "view" && key !== "fov") continue;
      const inputs = box.querySelectorAll("input[type=range]");
      const v = Array.isArray(o[key]) ? o[key] : [o[key]];
      inputs.forEach((inp, i) => { inp.value = v[i]; });
      box.querySelector(".value").textContent = v.map(fmt).join(", ");
    }
  };
  overlay.addEventListener("pointerdown", (ev) => {
    overlay.setPointerCapture(ev.pointerId);
    last = [ev.clientX, ev.clientY];
  });
  overlay.addEventListener("pointermove", (ev) => {
    if (!last) return;
    const [dx, dy] = [ev.clientX - last[0], ev.clientY - last[1]];
    last = [ev.clientX, ev.clientY];
    let az = o.view[0] - dx * 0.4;
    az = ((((az + 180) % 360) + 360) % 360) - 180;
    const el = Math.max(-89, Math.min(89, o.view[1] + dy * 0.4));
    o.view = [Math.round(az * 10) / 10, Math.round(el * 10) / 10];
    sync();
    send(false);
  });
  const up = () => { last = null; };
  overlay.addEventListener("pointerup", up);
  overlay.addEventListener("pointercancel", up);
  overlay.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const fov = o.fov * Math.exp(ev.deltaY * 0.001);
    o.fov = Math.round(Math.max(5, Math.min(120, fov)) * 10) / 10;
    sync();
    send(false);
  }, { passive: false });
}

// ---- layout ----

function fit() {
  const wrap = $("stage-wrap");
  const [w, h] = [app.state.width, app.state.height];
  const scale = Math.min((wrap.clientWidth - 40) / w, (wrap.clientHeight - 40) / h);
  const stage = $("stage");
  stage.style.width = Math.max(1, w * scale) + "px";
  stage.style.height = Math.max(1, h * scale) + "px";
}

async function start() {
  const r = await fetch(api("/api/state"));
  if (!r.ok) {
    showError(await r.text());
    return;
  }
  app.state = await r.json();
  app.options = app.state.options;
  app.output = app.state.output;
  app.guides = app.state.guides;
  $("name").textContent = app.state.name;
  const overlay = $("overlay");
  overlay.setAttribute("viewBox", `0 0 ${app.state.width} ${app.state.height}`);
  overlay.setAttribute("preserveAspectRatio", "none");
  buildControls();
  ["svg", "pdf", "png"].forEach((f, i) => {
    const a = $("export-" + f);
    a.href = api("/api/export?format=" + f);
    a.download = app.state.exports[i];
  });
  $("copy-command").addEventListener("click", async () => {
    const text = $("command").value;
    try {
      await navigator.clipboard.writeText(text);
    } catch (e) {
      $("command").select();
      document.execCommand("copy");
    }
  });
  $("show-source").addEventListener("change", () => {
    $("source").hidden = !$("show-source").checked;
    if ($("show-source").checked) refreshSource();
  });
  $("source-opacity").addEventListener("input", () => {
    $("source").style.opacity = $("source-opacity").value;
  });
  if (app.state["has-source"]) refreshSource();
  else $("source").hidden = true;
  if (app.state.kind === "image") setupImageTools();
  else setupOrbit();
  window.addEventListener("resize", fit);
  fit();
  send(app.state.kind === "image");
}

start();
