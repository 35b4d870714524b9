// The instructor console: draws the session's state from the server's
// WebSocket stream and sends the instructor's (or operator's) actions back.
"use strict";
const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
const HISTORY_S = 60;
let ws = null;
let role = null;
let history = []; // [t, tip excursion m, force N]
let forceTarget = 0;
let lastT = 0;
const notes = [];

function text(el, s) { if (el.textContent !== s) el.textContent = s; }
function fmt(v, digits, unit) { return v === null || v === undefined ? "–" : v.toFixed(digits) + (unit ? " " + unit : ""); }
function say(s) { text($("message"), s); }

function send(msg) {
  if (!ws || ws.readyState !== WebSocket.OPEN) { say("not connected"); return; }
  ws.send(JSON.stringify(msg));
}
function action(a) { send({ action: a }); }

function connect() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  ws = new WebSocket(`${proto}//${location.host}/ws?token=${encodeURIComponent(token)}`);
  ws.onopen = () => { text($("conn"), "online"); $("conn").className = "conn-up"; };
  ws.onclose = () => { text($("conn"), "offline: reconnecting"); $("conn").className = "conn-down"; setTimeout(connect, 1000); };
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { return; }
    if (m.type === "hello") hello(m);
    else if (m.type === "state") draw(m.frame);
    else if (m.type === "refused") say("refused: " + m.reason);
    else if (m.type === "ok") { say(""); if (m.what === "instructor_note") noteAccepted(); }
  };
}

function hello(m) {
  role = m.role;
  document.body.className = "role-" + role;
  text($("role"), role + " #" + m.id);
  history = m.history || [];
  if (role === "instructor" && !record) loadRecords();
  const box = $("fault-buttons");
  box.replaceChildren();
  for (const f of m.faults) {
    const b = document.createElement("button");
    b.textContent = f.kind.replaceAll("_", " ");
    b.dataset.fault = f.kind;
    if (f.needs_station_keeping) b.dataset.station = "1";
    b.onclick = () => {
      const axis = f.needs_axis ? $("fault-axis").value : null;
      const rate = f.rate_unit ? Number($("fault-rate").value) : 0;
      action({ inject_fault: { kind: f.kind, axis: axis, rate: rate } });
    };
    box.appendChild(b);
  }
}

function draw(f) {
  lastT = f.t_s;
  forceTarget = f.force_target_n;
  const light = $("light");
  if (light.dataset.light !== f.light) { light.dataset.light = f.light; light.setAttribute("aria-label", "traffic light " + f.light); }
  text($("state"), f.state.replace("_", "-").toUpperCase());
  text($("countdown"), f.countdown_s === null ? "–" : f.countdown_s.toFixed(1) + " s");
  text($("mode"), f.mode.toUpperCase());
  text($("preset"), "(" + f.preset + ")");
  text($("scenario"), f.scenario);
  text($("paused"), f.paused ? "PAUSED" : "");
  text($("time"), f.t_s.toFixed(1) + " s" + (f.failure ? " — stopped: " + f.failure : ""));
  text($("dp"), f.dp ? `${f.dp.status.toUpperCase()}, offset ${f.dp.offset_m.toFixed(1)} m, wind ${f.dp.wind_m_s.toFixed(0)} m/s` : "no station keeping");
  for (const b of document.querySelectorAll("button[data-station]")) b.disabled = !f.dp;
  text($("sea"), f.hs_m === null ? "prescribed motion" : `Hs ${f.hs_m.toFixed(2)} m, Tp ${fmt(f.tp_s, 1, "s")}, heading ${fmt(f.heading_deg, 0, "°")}`);
  text($("horn"), f.horn ? "SOUNDING" : "quiet");
  const last = history.length ? history[history.length - 1] : null;
  if (last && f.t_s < last[0]) history = [];
  if (!last || f.t_s > last[0]) history.push([f.t_s, f.tip_excursion_m === null ? 0 : f.tip_excursion_m, f.contact_force_n]);
  while (history.length && f.t_s - history[0][0] > HISTORY_S) history.shift();
  plot($("plot-tip"), 1, null);
  plot($("plot-force"), 2, forceTarget);
  drawLog(f.log);
  drawExercise(f.exercise);
  drawList($("clients"), f.clients.map((c) => `${c.role} #${c.id} from ${c.address}, ${Math.round(c.connected_s)} s`));
  if (role === "instructor") {
    drawFaults(f.faults || []);
    drawList($("events"), (f.events || []).slice().reverse());
  }
}

function drawList(el, items) {
  const key = items.join("\n");
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  el.replaceChildren(...items.map((s) => { const li = document.createElement("li"); li.textContent = s; return li; }));
}

function drawLog(lines) {
  const el = $("log");
  const key = lines.map((l) => l.t_s + l.text + l.count).join("|");
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  el.replaceChildren(...lines.slice().reverse().map((l) => {
    const li = document.createElement("li");
    li.className = l.kind;
    li.textContent = `${l.t_s.toFixed(1)} s  ${l.text}`;
    if (l.count > 1) { const c = document.createElement("span"); c.className = "count"; c.textContent = `×${l.count}`; li.appendChild(c); }
    return li;
  }));
}

function drawFaults(faults) {
  const el = $("faults");
  const key = faults.map((f) => f.label).join(",");
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  if (!faults.length) { const li = document.createElement("li"); li.className = "none"; li.textContent = "none"; el.replaceChildren(li); return; }
  el.replaceChildren(...faults.map((f) => {
    const li = document.createElement("li");
    li.textContent = f.label.replaceAll("_", " ") + " ";
    const b = document.createElement("button");
    b.textContent = "clear";
    const [kind, axis] = f.label.split(":");
    b.onclick = () => action({ clear_fault: { kind: kind, axis: axis || null } });
    li.appendChild(b);
    return li;
  }));
}

function drawExercise(e) {
  const el = $("exercise-body");
  if (!e) { text(el, "no exercise: a free session"); el.className = "none"; return; }
  el.className = "";
  const parts = [`${e.title}: ${e.t_s.toFixed(0)} of ${e.duration_s.toFixed(0)} s, ${e.points.toFixed(1)} of ${e.points_max.toFixed(0)} points`];
  for (const o of e.objectives) parts.push((o.met_at_s === null ? "○ " : "● ") + o.text + (o.met_at_s === null ? "" : ` (met at ${o.met_at_s.toFixed(1)} s)`));
  if (e.finished) parts.push(`finished: ${e.finished[0].toFixed(1)} points, ${e.finished[1] ? "passed" : "not passed"}`);
  const key = parts.join("\n");
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  el.replaceChildren(...parts.map((s, i) => { const d = document.createElement("div"); d.textContent = s; if (i > 0 && s.startsWith("●")) d.className = "met"; return d; }));
}

function plot(canvas, k, target) {
  const g = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height;
  g.clearRect(0, 0, w, h);
  if (history.length < 2) return;
  const t1 = history[history.length - 1][0], t0 = t1 - HISTORY_S;
  let hi = target ? target * 1.6 : 0.05;
  for (const p of history) hi = Math.max(hi, p[k] * 1.1);
  const x = (t) => ((t - t0) / HISTORY_S) * w;
  const y = (v) => h - 4 - (v / hi) * (h - 8);
  g.strokeStyle = "#3a444f"; g.lineWidth = 1;
  g.beginPath(); g.moveTo(0, y(0)); g.lineTo(w, y(0)); g.stroke();
  if (target) {
    g.strokeStyle = "#4cc46a"; g.setLineDash([4, 4]);
    for (const f of [1, 0.75, 1.25]) { g.beginPath(); g.moveTo(0, y(target * f)); g.lineTo(w, y(target * f)); g.stroke(); }
    g.setLineDash([]);
  }
  g.strokeStyle = "#8fc3ff"; g.lineWidth = 2;
  g.beginPath();
  history.forEach((p, i) => (i ? g.lineTo(x(p[0]), y(p[k])) : g.moveTo(x(p[0]), y(p[k]))));
  g.stroke();
  g.fillStyle = "#9aa3ad"; g.font = "12px system-ui";
  g.fillText(hi.toPrecision(3), 4, 14);
}

function noteAccepted() {
  const n = notes.shift();
  if (!n) return;
  const li = document.createElement("li");
  li.textContent = `t = ${n.t.toFixed(1)} s (added ${n.at}): ${n.text}`;
  $("notes").prepend(li);
}

document.querySelectorAll("button[data-action]").forEach((b) => { b.onclick = () => action(b.dataset.action); });
document.querySelectorAll("button[data-control]").forEach((b) => { b.onclick = () => send({ control: b.dataset.control }); });
$("sea-form").onsubmit = (ev) => {
  ev.preventDefault();
  action({ set_sea_state: { hs_m: Number($("hs").value), tp_s: Number($("tp").value), heading_deg: Number($("heading").value), ramp_s: Number($("ramp").value) } });
};
$("note-form").onsubmit = (ev) => {
  ev.preventDefault();
  const t = $("note").value.trim();
  if (!t) return;
  notes.push({ t: lastT, at: new Date().toLocaleTimeString(), text: t });
  action({ instructor_note: t });
  $("note").value = "";
};
connect();

// The training record (the instructor's page): the trainees, the chosen
// trainee's attempts with a link to each debrief, and each rule's points
// over their attempts.
const RULE_COLOURS = ["#4cc46a", "#f0c419", "#8fc3ff", "#e5463b", "#c792ea", "#ff9e64", "#9aa3ad"];
let record = null;

function loadRecords() {
  fetch(`/records?token=${encodeURIComponent(token)}`, { cache: "no-store" })
    .then((r) => r.ok ? r.json() : r.text().then((t) => { throw new Error(t.trim()); }))
    .then((data) => { record = data; showTrainees(); })
    .catch((e) => text($("records-status"), "no training record: " + e.message));
}

function showTrainees() {
  const sel = $("records-trainee");
  const chosen = sel.value;
  sel.replaceChildren();
  for (const t of record.trainees) {
    const o = document.createElement("option");
    o.value = t.id;
    o.textContent = `${t.display_name} (${t.id}): ${t.attempts} attempts, ${t.passed} passed`;
    sel.appendChild(o);
  }
  if (record.trainees.some((t) => t.id === chosen)) sel.value = chosen;
  showAttempts();
}

function showAttempts() {
  const id = $("records-trainee").value;
  const rows = record ? record.attempts.filter((a) => a.trainee === id) : [];
  text($("records-status"), record.trainees.length ? `${rows.length} attempts` : "no trainee in the record yet");
  const body = $("records-attempts").tBodies[0];
  body.replaceChildren();
  for (const a of rows) {
    const tr = document.createElement("tr");
    tr.dataset.attempt = a.id;
    const cell = (s, cls) => { const td = document.createElement("td"); td.textContent = s; if (cls) td.className = cls; tr.appendChild(td); };
    cell(a.started.replace("T", " ").slice(0, 19));
    cell(a.exercise_title || a.exercise);
    cell(a.outcome, "outcome-" + a.outcome);
    cell(a.total === null ? "–" : `${a.total.toFixed(1)} of ${a.max.toFixed(0)}`);
    const td = document.createElement("td");
    if (a.recording_path) {
      const link = document.createElement("a");
      link.href = `/records/report?attempt=${a.id}&token=${encodeURIComponent(token)}`;
      link.target = "_blank";
      link.rel = "noopener";
      link.textContent = "report";
      td.appendChild(link);
    } else td.textContent = "not recorded";
    tr.appendChild(td);
    body.appendChild(tr);
  }
  plotRules(rows.filter((a) => a.rules.length));
}

// one polyline per rule: its points over max, attempt by attempt
function plotRules(rows) {
  const svg = $("records-plot");
  svg.replaceChildren();
  const legend = $("records-legend");
  legend.replaceChildren();
  const ns = "http://www.w3.org/2000/svg";
  const names = [...new Set(rows.flatMap((a) => a.rules.map((r) => r.metric)))];
  const x = (i) => rows.length < 2 ? 280 : 20 + i * 520 / (rows.length - 1);
  const y = (f) => 150 - 140 * Math.max(0, Math.min(1, f));
  names.forEach((name, k) => {
    const pts = [];
    rows.forEach((a, i) => {
      const r = a.rules.find((r) => r.metric === name);
      if (r && r.max_points > 0) pts.push(`${x(i).toFixed(1)},${y(r.points / r.max_points).toFixed(1)}`);
    });
    const line = document.createElementNS(ns, "polyline");
    line.setAttribute("points", pts.join(" "));
    line.setAttribute("fill", "none");
    line.setAttribute("stroke", RULE_COLOURS[k % RULE_COLOURS.length]);
    line.setAttribute("stroke-width", "2");
    line.dataset.rule = name;
    svg.appendChild(line);
    const li = document.createElement("li");
    li.textContent = name.replaceAll("_", " ");
    li.style.color = RULE_COLOURS[k % RULE_COLOURS.length];
    legend.appendChild(li);
  });
}

$("records-trainee").onchange = showAttempts;
$("records-reload").onclick = loadRecords;
