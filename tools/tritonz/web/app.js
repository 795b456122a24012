// The TritonZ pilot page. Video: the multipart JPEG stream read part by part (each part's X-Seq
// and X-Capture-Ns headers match detections to frames and time the display). Telemetry: server-
// sent events. Commands: one POST every 50 ms while the page is open and visible, neutral when
// nothing is held; nothing at all once it is closed or hidden, so propulsion's failsafe acts.
"use strict";

const $ = (id) => document.getElementById(id);
const short = (name, prefix) => (name || "").replace(prefix, "");

// What a test or the benchmark reads over the DevTools protocol.
window.tritonz = { frames: 0, lastSeq: 0, latenciesMs: [], telemetry: null, detections: null, commandsSent: 0,
                   alarms: [], alarmSounds: 0 };

// ---- video --------------------------------------------------------------------------------
const canvas = $("video");
const ctx2d = canvas.getContext("2d");
let detections = null;

function drawDetections(seq) {
  // Detections name their frame; boxes older than half a second behind the shown frame are gone.
  if (!detections || seq - detections.frame_seq > 15) return;
  ctx2d.lineWidth = 2;
  ctx2d.font = "14px sans-serif";
  for (const o of detections.objects) {
    const x = o.x * canvas.width, y = o.y * canvas.height;
    const w = o.width * canvas.width, h = o.height * canvas.height;
    ctx2d.strokeStyle = o.label.startsWith("aruco") ? "#40ff60" : "#ff40c0";
    ctx2d.strokeRect(x, y, w, h);
    ctx2d.fillStyle = ctx2d.strokeStyle;
    ctx2d.fillText(`${o.label} ${(o.confidence * 100).toFixed(0)}%`, x, Math.max(12, y - 4));
  }
}

function indexOf(buf, len, pattern, from) {
  outer: for (let i = from; i + pattern.length <= len; i++) {
    for (let j = 0; j < pattern.length; j++) if (buf[i + j] !== pattern[j]) continue outer;
    return i;
  }
  return -1;
}

async function showFrame(bytes, seq, captureNs) {
  const bitmap = await createImageBitmap(new Blob([bytes], { type: "image/jpeg" }));
  if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
  }
  ctx2d.drawImage(bitmap, 0, 0);
  bitmap.close();
  drawDetections(seq);
  const t = window.tritonz;
  t.frames++;
  t.lastSeq = seq;
  // Same host: the capture stamp is this machine's wall clock too.
  t.latenciesMs.push(Date.now() - captureNs / 1e6);
  if (t.latenciesMs.length > 600) t.latenciesMs.shift();
}

// Reading never waits for drawing: while one frame decodes, only the newest one waits behind it,
// so a slow decode drops frames instead of queueing them (a queue would be latency).
let pending = null, drawing = false;
function offer(jpeg, seq, cap) {
  pending = [jpeg, seq, cap];
  window.tritonz.framesReceived = (window.tritonz.framesReceived || 0) + 1;
  if (!drawing) drawPending();
}
async function drawPending() {
  drawing = true;
  while (pending) {
    const [jpeg, seq, cap] = pending;
    pending = null;
    try { await showFrame(jpeg, seq, cap); } catch (e) { /* a frame that does not decode costs one frame */ }
  }
  drawing = false;
}

async function readVideo() {
  const headerEnd = new TextEncoder().encode("\r\n\r\n");
  for (;;) {
    try {
      const res = await fetch("/video.mjpg", { cache: "no-store" });
      if (res.status === 401) { showSignIn("the server asks for the pilot token again"); return; }
      const reader = res.body.getReader();
      let buf = new Uint8Array(1 << 20), len = 0;
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        if (len + value.length > buf.length) {
          const bigger = new Uint8Array(Math.max(buf.length * 2, len + value.length));
          bigger.set(buf.subarray(0, len));
          buf = bigger;
        }
        buf.set(value, len);
        len += value.length;
        for (;;) {
          const h = indexOf(buf, len, headerEnd, 0);
          if (h < 0) break;
          const head = new TextDecoder().decode(buf.subarray(0, h));
          const size = parseInt((/Content-Length: *(\d+)/i.exec(head) || [])[1], 10);
          const seq = parseInt((/X-Seq: *(\d+)/i.exec(head) || [0, 0])[1], 10);
          const cap = Number((/X-Capture-Ns: *(\d+)/i.exec(head) || [0, 0])[1]);
          const start = h + headerEnd.length;
          if (!(size >= 0)) { len = 0; break; }  // not our stream: start over
          if (len < start + size + 2) break;  // the rest of this frame is still coming
          const jpeg = buf.slice(start, start + size);
          buf.copyWithin(0, start + size + 2, len);
          len -= start + size + 2;
          offer(jpeg, seq, cap);
        }
      }
    } catch (e) {
      $("video-info").textContent = "video: " + e;
    }
    await new Promise((r) => setTimeout(r, 1000));  // the server went away: try again
  }
}

setInterval(() => {
  const t = window.tritonz, l = t.latenciesMs.slice(-30).sort((a, b) => a - b);
  const fps = t.frames - (t._framesBefore || 0);
  t._framesBefore = t.frames;
  $("video-info").textContent = t.frames === 0 ? "no video yet"
    : `${fps} fps, capture to screen ${l.length ? l[l.length >> 1].toFixed(0) : "-"} ms, frame ${t.lastSeq}`;
}, 1000);

// ---- telemetry ----------------------------------------------------------------------------
function age(doc, key) { return doc[key + "_stale"] ? ` <span class="stale">STALE ${doc[key + "_age_s"].toFixed(1)} s</span>` : ""; }

function render(doc) {
  window.tritonz.telemetry = doc;
  const p = doc.propulsion;
  const state = $("state"), fs = $("failsafe");
  if (!p) {
    state.textContent = "no propulsion"; state.className = "badge warn";
    fs.textContent = ""; $("source").textContent = "";
  } else {
    state.textContent = doc.propulsion_stale ? "STALE" : p.armed ? "ARMED" : "disarmed";
    state.className = "badge " + (doc.propulsion_stale ? "warn" : p.armed ? "armed" : "ok");
    fs.textContent = p.failsafe_active ? "FAILSAFE " + short(p.failsafe_reason, "FAILSAFE_") : "no failsafe";
    fs.className = "badge " + (p.failsafe_active ? "warn" : "ok");
    // Who drives as DDS ownership decided (the writer's process and strength), not what its
    // samples claim; a writer stronger than this page's means the page is not followed.
    const who = doc.in_control;
    const outranked = p.in_control_strength > doc.page_strength;
    $("source").textContent = (outranked ? "OUTRANKED: " : "in control: ") + who +
      (p.armed_state_by && p.armed_state_by !== "tritonz-web" ? `, ${p.armed ? "armed" : "disarmed"} by ${p.armed_state_by}` : "");
    $("source").className = "badge" + (outranked ? " warn" : "");
    const e = p.last_event;
    $("event").textContent = e && e.stamp_ns > 0 ? `${short(e.reason, "FAILSAFE_")}: ${e.detail}` : "-";
  }
  const env = doc.environment;
  $("environment").innerHTML = env ? `${env.temperature_c.toFixed(1)} C, ${env.humidity_pct.toFixed(0)} % RH${env.valid ? "" : " INVALID"}${age(doc, "environment")}` : "-";
  const b = doc.battery;
  $("battery").innerHTML = b ? `${b.voltage_v.toFixed(2)} V, ${b.remaining_pct.toFixed(0)} %${b.critical ? " CRITICAL" : b.low ? " LOW" : ""}${age(doc, "battery")}` : "-";
  const n = doc.navigation;
  $("navigation").innerHTML = n ? `${n.depth_m.toFixed(2)} m, heading ${String(Math.round(((n.heading_rad * 180 / Math.PI) % 360 + 360) % 360) % 360).padStart(3, "0")} (ground truth)${age(doc, "navigation")}`
    : "no simulator";
  renderInstruments(doc);
  const k = doc.leak;
  $("leak").innerHTML = k ? (k.detected ? `<b class="stale">LEAK (${k.location})</b>` : "dry") + age(doc, "leak") : "-";
  const link = doc.tether;
  $("tether").innerHTML = !link ? "-" : link.lost ? `<b class="stale">LINK LOST</b> (no telemetry for ${(link.telemetry_age_ms / 1000).toFixed(1)} s)`
    : link.propulsion_silent ? `up; <b class="stale">PROPULSION SILENT</b> (no thruster outputs for ${(link.telemetry_age_ms / 1000).toFixed(1)} s)`
    : link.telemetry_age_ms === null ? "no telemetry yet"
    : `telemetry ${link.telemetry_age_ms.toFixed(0)} ms ago, loss ${link.loss_pct === null ? "-" : link.loss_pct.toFixed(1) + " %"}` +
      (link.clock_offset_warning ? `, <span class="stale">vehicle clock ${(link.clock_offset_ms / 1000).toFixed(1)} s off</span>` : "");
  const ln = doc.link;
  $("link").innerHTML = !ln ? "no gateway"
    : ln.frames_received === 0 ? `NEVER HEARD${age(doc, "link")}`
    : `${ln.connected ? "connected" : "NOT HEARD"}, loss ${ln.loss_pct.toFixed(0)} %, ${ln.rssi_dbm} dBm${age(doc, "link")}`;
  const g = doc.gripper;
  $("gripper").innerHTML = g ? `position ${g.position.toFixed(2)}${g.stalled ? ", holding an object" : ""}${g.moving ? ", moving" : ""}${age(doc, "gripper")}` : "no gripper";
  const v = doc.video;
  $("video-setting").innerHTML = v ? `${v.width}x${v.height} at ${v.fps.toFixed(0)} fps, quality ${v.jpeg_quality}, level ${v.level}${v.level > 0 ? " (" + v.reason + ")" : ""}${age(doc, "video")}` : "no camera";
  const t = doc.thrusters;
  $("thrusters").innerHTML = (t ? t.thrusters : []).map((th) => {
    const e = th.effort, left = e < 0 ? 50 + 50 * e : 50, width = 50 * Math.abs(e);
    return `<div class="thruster" data-name="${th.name}"><span>${th.name}</span><div class="bar"><div class="fill" style="left:${left}%;width:${width}%"></div></div><span class="effort">${e >= 0 ? "+" : ""}${e.toFixed(2)}</span></div>`;
  }).join("");
}

// ---- mode, depth, heading, attitude ------------------------------------------------------
const compass = (rad) => String(Math.round(((rad * 180 / Math.PI) % 360 + 360) % 360) % 360).padStart(3, "0");
const holdsDepth = (m) => m === "VEHICLE_MODE_DEPTH_HOLD" || m === "VEHICLE_MODE_STABILIZE";
const holdsHeading = (m) => m === "VEHICLE_MODE_HEADING_HOLD" || m === "VEHICLE_MODE_STABILIZE";
// A reading older than its limit, or marked invalid, is never drawn as live.
function reading(doc, key) {
  const r = doc[key];
  if (!r) return { text: "-", live: false };
  if (doc[key + "_stale"]) return { text: `STALE ${doc[key + "_age_s"].toFixed(1)} s`, live: false };
  if (!r.valid) return { text: "INVALID", live: false };
  return { text: null, live: true, r };
}
function renderInstruments(doc) {
  const p = doc.propulsion && !doc.propulsion_stale ? doc.propulsion : null;
  for (const b of document.querySelectorAll("button[data-mode]")) {
    b.classList.toggle("active", !!p && p.mode === "VEHICLE_MODE_" + b.dataset.mode.replace("-", "_").toUpperCase());
  }
  const d = reading(doc, "depth");
  $("depth").textContent = d.live ? d.r.depth_m.toFixed(2) + " m" : d.text;
  $("depth").classList.toggle("stale", !d.live && d.text !== "-");
  // A hold runs armed and outside a failsafe; before the arm it engages where the vehicle is then.
  const running = p && p.armed && (!p.failsafe_active || p.holding_depth_on_pilot_loss);
  const idle = p && !p.armed ? "engages at the arm" : "paused (failsafe)";
  $("depth-target").textContent = !p || !holdsDepth(p.mode) ? ""
    : running ? `holding ${p.depth_target_m.toFixed(2)} m (${p.depth_error_m >= 0 ? "+" : ""}${p.depth_error_m.toFixed(2)})` : idle;
  const a = reading(doc, "attitude");
  $("heading").textContent = a.live ? compass(a.r.heading_rad) : a.text;
  $("heading").classList.toggle("stale", !a.live && a.text !== "-");
  $("heading-target").textContent = !p || !holdsHeading(p.mode) ? ""
    : running ? `holding ${compass(p.heading_target_rad)} (${(p.heading_error_rad * 180 / Math.PI).toFixed(1)} deg)` : idle;
  drawAttitude(a.live ? a.r : null);
}
// An artificial horizon: the sky and water split by the horizon line, rolled and pitched as
// the vehicle is (10 degrees of pitch per 12 pixels); grey with a cross when there is no live reading.
function drawAttitude(r) {
  const c = $("attitude"), g = c.getContext("2d"), w = c.width, h = c.height;
  g.save();
  g.clearRect(0, 0, w, h);
  g.beginPath(); g.arc(w / 2, h / 2, w / 2 - 1, 0, 2 * Math.PI); g.clip();
  if (!r) {
    g.fillStyle = "#3a4a50"; g.fillRect(0, 0, w, h);
    g.strokeStyle = "#e0a040"; g.lineWidth = 3;
    g.beginPath(); g.moveTo(20, 20); g.lineTo(w - 20, h - 20); g.moveTo(w - 20, 20); g.lineTo(20, h - 20); g.stroke();
  } else {
    g.translate(w / 2, h / 2);
    g.rotate(-r.roll_rad);
    g.translate(0, r.pitch_rad * 180 / Math.PI * 1.2);
    g.fillStyle = "#2f6f9f"; g.fillRect(-w, -2 * h, 2 * w, 2 * h);
    g.fillStyle = "#1b3b2b"; g.fillRect(-w, 0, 2 * w, 2 * h);
    g.strokeStyle = "#fff"; g.lineWidth = 2;
    g.beginPath(); g.moveTo(-w, 0); g.lineTo(w, 0); g.stroke();
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.strokeStyle = "#f0c040"; g.lineWidth = 3;  // the vehicle, fixed
    g.beginPath(); g.moveTo(w / 2 - 30, h / 2); g.lineTo(w / 2 - 8, h / 2); g.moveTo(w / 2 + 8, h / 2); g.lineTo(w / 2 + 30, h / 2); g.stroke();
  }
  g.restore();
  window.tritonz.attitudeDrawn = r ? { roll_rad: r.roll_rad, pitch_rad: r.pitch_rad } : null;
}

// ---- alarms -------------------------------------------------------------------------------
// What a pilot must not miss, in a red band over the page, with a sound each time one starts.
function alarmsOf(doc) {
  const out = [], p = doc.propulsion, link = doc.tether || {};
  if (doc.leak && doc.leak.detected) out.push(`LEAK (${doc.leak.location})`);
  if (doc.battery && doc.battery.critical) out.push("BATTERY CRITICAL");
  else if (doc.battery && doc.battery.low) out.push("BATTERY LOW");
  if (link.lost) out.push("LINK LOST");
  else if (!p) out.push("NO PROPULSION");
  else if (doc.propulsion_stale || link.propulsion_silent) out.push("PROPULSION LOST");
  else if (p.failsafe_active && p.failsafe_reason === "FAILSAFE_PILOT_LOSS") out.push("PILOT LINK LOST: thrusters neutral");
  return out;
}
let audio = null;
function beep() {
  window.tritonz.alarmSounds++;
  try {
    audio = audio || new AudioContext();
    for (const at of [0, 0.35]) {
      const o = audio.createOscillator(), g = audio.createGain();
      o.frequency.value = 880;
      g.gain.value = 0.2;
      o.connect(g).connect(audio.destination);
      o.start(audio.currentTime + at);
      o.stop(audio.currentTime + at + 0.25);
    }
  } catch (e) { /* no audio device: the band is still there */ }
}
// Browsers start sound only after a gesture on the page: the first key or click unlocks it.
for (const ev of ["pointerdown", "keydown"]) window.addEventListener(ev, () => { if (audio) audio.resume(); else { try { audio = new AudioContext(); } catch (e) {} } });
function showAlarms(list) {
  const t = window.tritonz;
  if (list.some((a) => !t.alarms.includes(a))) beep();
  t.alarms = list;
  $("alarm").hidden = list.length === 0;
  $("alarm").textContent = list.join("  |  ");
}

// No telemetry for 1.5 s (the server frozen, the network gone): nothing on the page is live.
let lastTelemetry = Date.now();
setInterval(() => {
  if (Date.now() - lastTelemetry <= 1500) return;
  $("state").textContent = "NO TELEMETRY"; $("state").className = "badge warn";
  showAlarms(["NO TELEMETRY from tritonz web for " + ((Date.now() - lastTelemetry) / 1000).toFixed(0) + " s"]);
}, 250);

let events = null;
function readEvents() {
  events = new EventSource("/events");
  events.addEventListener("telemetry", (ev) => {
    const doc = JSON.parse(ev.data);
    lastTelemetry = Date.now();
    render(doc);
    showAlarms(alarmsOf(doc));
    $("conn").textContent = "";
  });
  events.addEventListener("detections", (ev) => { detections = JSON.parse(ev.data); window.tritonz.detections = detections; });
  events.onerror = () => {
    $("conn").textContent = "server not answering"; $("state").textContent = "no link"; $("state").className = "badge warn";
    // Refused (a 401) it stays closed: ask the server whether the page must sign in again.
    if (events.readyState === EventSource.CLOSED) { events = null; setTimeout(checkSession, 1000); }
  };
}

// ---- commands -----------------------------------------------------------------------------
const held = new Map();  // axis -> value, from buttons and keys
const keys = { w: ["surge", 1], s: ["surge", -1], q: ["sway", -1], e: ["sway", 1], r: ["heave", -1], f: ["heave", 1], a: ["yaw", -1], d: ["yaw", 1] };
let grip = null;

function axis(name) { let v = 0; for (const [k, val] of held) if (k.startsWith(name + ":")) v += val; return Math.max(-1, Math.min(1, v)); }

async function post(url) {
  if (signIn.needed && !signIn.done) return { ok: false, message: "sign in with the pilot token first" };
  try {
    const r = await fetch(url, { method: "POST", cache: "no-store" });
    if (r.status === 401) showSignIn("the server asks for the pilot token again");
    return await r.json();
  } catch (e) {
    return { ok: false, message: String(e) };
  }
}

// ---- gamepad ------------------------------------------------------------------------------
// The browser's Gamepad API with teleop's mapping (GET /api/gamepad, in SDL's names) and its
// rules (tools/tritonz/gamepad_pilot.hpp): a pad that appears (a new one, or this page shown
// again), or after its centre button, sends neutral until every stick has been seen centred
// (150 ms on at the earliest); a gripper button held as it appears acts once pressed afresh; NaN
// or out-of-range values, or a pad not in the standard layout, make it ignored (one console
// line); a pad that disappears stops the page's commands, so propulsion's pilot timeout acts,
// until the pad is back or a page control is used. Unlike teleop --gamepad, the page arms
// without a pad: it has its own controls.
const padAxisIndex = { leftx: 0, lefty: 1, rightx: 2, righty: 3 };   // the standard layout's axes
const padTriggerButton = { lefttrigger: 6, righttrigger: 7 };         // its triggers are buttons
const padButtonIndex = { a: 0, b: 1, x: 2, y: 3, leftshoulder: 4, rightshoulder: 5, back: 8, start: 9,
                         leftstick: 10, rightstick: 11, dpup: 12, dpdown: 13, dpleft: 14, dpright: 15, guide: 16 };
const padSettleMs = 150;
const pad = { mapping: null, phase: "absent", values: { surge: 0, sway: 0, heave: 0, yaw: 0 }, buttons: {},
              stopped: false, name: "", key: "", grip: null, gripReleased: false, appearedAt: 0, why: "" };
window.tritonz.pad = pad;
function readGamepadMapping() {
  fetch("/api/gamepad", { cache: "no-store" }).then((r) => (r.ok ? r.json() : Promise.reject(r.status))).then((m) => {
    pad.mapping = m;
    $("gain").value = m.initial_gain; $("gain-value").textContent = $("gain").value;
  }).catch(() => {});
}

function shapeAxis(raw, m) {
  const v = m.invert ? -raw : raw, a = Math.min(1, Math.abs(v));
  if (a <= m.deadband) return 0;
  const x = (a - m.deadband) / (1 - m.deadband);
  return Math.sign(v) * ((1 - m.expo) * x + m.expo * x * x * x);
}
// Every axis the pad has, in SDL's names: sticks -1..1, triggers 0..1.
function padRaw(gp) {
  const out = {};
  for (const [name, i] of Object.entries(padAxisIndex)) out[name] = { v: gp.axes[i], low: -1 };
  for (const [name, i] of Object.entries(padTriggerButton)) out[name] = { v: gp.buttons[i] ? gp.buttons[i].value : 0, low: 0 };
  return out;
}
function padCentred() { return Object.values(pad.values).every((v) => v === 0); }
function padReleaseGrip() { if (pad.grip) { gripHold(null); pad.grip = null; } }
function padLost(why) {
  if (pad.phase === "waiting" || pad.phase === "driving") pad.stopped = true;
  if (pad.phase !== "absent") console.warn(`gamepad ${why}: commands stopped, propulsion goes neutral at its pilot timeout`);
  pad.phase = "absent";
  padReleaseGrip();
}
function padIgnore(why) {
  if (pad.phase !== "ignored") console.warn(`gamepad: ${why}: the pad is ignored until it reports valid, centred sticks`);
  if (pad.phase === "waiting" || pad.phase === "driving") pad.stopped = true;
  pad.phase = "ignored";
  pad.why = why;
  padReleaseGrip();
}
// Reads the pad; returns the functions whose buttons were pressed since the last read.
function readPad() {
  const m = pad.mapping;
  const gp = m && [...(navigator.getGamepads ? navigator.getGamepads() : [])].find((g) => g && g.connected);
  if (!gp) { padLost("lost"); return []; }
  const key = `${gp.index}:${gp.id}`;
  if (key !== pad.key && pad.key !== "") padLost("changed to " + gp.id);  // another pad: a fresh start
  pad.key = key;
  pad.name = gp.id;
  if (gp.mapping !== "standard") { padIgnore(`${gp.id} is not in the browser's standard layout`); return []; }
  const raw = padRaw(gp);
  for (const [name, r] of Object.entries(raw)) {
    if (typeof r.v !== "number" || !Number.isFinite(r.v) || r.v < r.low - 1e-3 || r.v > 1 + 1e-3) {
      padIgnore(`axis ${name} reports ${r.v} (expected ${r.low} to 1)`);
      return [];
    }
  }
  const values = {};
  for (const [axisName, am] of Object.entries(m.axes)) values[axisName] = shapeAxis(raw[am.axis].v, am);
  const down = {};
  for (const [f, name] of Object.entries(m.buttons)) {
    const b = gp.buttons[padButtonIndex[name]];
    down[f] = !!(b && b.pressed);
  }
  const now = performance.now();
  if (pad.phase === "absent" || pad.phase === "ignored") {
    // Neutral goes out until the sticks are centred; a button held as it appears is not a press.
    pad.buttons = down; pad.phase = "waiting"; pad.stopped = false; pad.appearedAt = now; pad.gripReleased = false;
  }
  pad.values = values;
  if (pad.phase === "waiting" && padCentred() && now - pad.appearedAt >= padSettleMs) pad.phase = "driving";
  if (!down.gripper_open && !down.gripper_close) pad.gripReleased = true;
  const pressed = Object.keys(down).filter((f) => down[f] && !pad.buttons[f]);
  pad.buttons = down;
  if (pressed.includes("centre") && pad.phase === "driving" && !padCentred()) pad.phase = "waiting";
  return pressed;
}
function padRefusal() {
  if (pad.phase === "ignored") return "arm refused: the gamepad is ignored (" + pad.why + ")";
  if (pad.phase !== "waiting" && pad.phase !== "driving") return null;
  for (const [name, v] of Object.entries(pad.values)) {
    if (v !== 0) return `arm refused: the pad's ${name} stick is off centre; centre it first`;
  }
  return null;
}
function showPad() {
  const el = $("pad");
  if (pad.phase === "absent" && !pad.stopped) { el.hidden = true; return; }
  el.hidden = false;
  const v = pad.values, f = (x) => (x >= 0 ? "+" : "") + x.toFixed(2);
  const values = `surge ${f(v.surge)} sway ${f(v.sway)} heave ${f(v.heave)} yaw ${f(v.yaw)}`;
  el.textContent = pad.phase === "driving" ? `pad ${values}`
    : pad.phase === "waiting" ? `pad: centre the sticks to drive (${values})`
    : pad.phase === "ignored" ? "pad: IGNORED (invalid values), commands stopped"
    : "pad: LOST, commands stopped";
  el.title = pad.phase === "ignored" ? pad.why : pad.name;
  el.className = pad.phase === "driving" ? "dim" : "stale";
}
const padGainStep = (d) => stepGain(d, 0.1);  // as teleop: never below 0.1 from the pad
const padActions = { arm: () => request("arm"), disarm: () => request("disarm"), manual: () => setMode("manual"),
                     depth_hold: () => setMode("depth-hold"), heading_hold: () => setMode("heading-hold"),
                     stabilize: () => setMode("stabilize"),
                     gain_up: () => padGainStep(pad.mapping.gain_step), gain_down: () => padGainStep(-pad.mapping.gain_step) };

setInterval(() => {
  if (document.hidden) {  // a page nobody looks at does not drive; shown again, its pad starts afresh
    if (pad.phase !== "absent") { pad.phase = "absent"; padReleaseGrip(); }
    return;
  }
  for (const f of readPad()) if (padActions[f]) padActions[f]();
  showPad();
  if (pad.phase === "driving" && pad.gripReleased) {
    const want = pad.buttons.gripper_open === pad.buttons.gripper_close ? null : pad.buttons.gripper_open ? "open" : "close";
    if (want !== pad.grip) { gripHold(want); pad.grip = want; }
  } else {
    padReleaseGrip();
  }
  if (held.size > 0) pad.stopped = false;  // a page control drives again
  if (pad.stopped || pad.phase === "ignored") return;
  const drive = (name) => Math.max(-1, Math.min(1, axis(name) + (pad.phase === "driving" ? pad.values[name] : 0)));
  const gain = $("gain").value;
  post(`/api/drive?surge=${drive("surge")}&sway=${drive("sway")}&heave=${drive("heave")}&yaw=${drive("yaw")}&gain=${gain}`);
  window.tritonz.commandsSent++;
  if (grip) post(`/api/gripper?action=${grip}`);
}, 50);

function hold(el, on) {
  const key = `${el.dataset.axis}:${el.dataset.value}:${el.textContent}`;
  if (on) held.set(key, Number(el.dataset.value)); else held.delete(key);
  el.classList.toggle("held", on);
}
for (const el of document.querySelectorAll("[data-axis]")) {
  el.addEventListener("pointerdown", () => hold(el, true));
  for (const ev of ["pointerup", "pointerleave", "pointercancel"]) el.addEventListener(ev, () => hold(el, false));
}
function gripHold(action) {
  if (grip && !action) post("/api/gripper?action=stop");
  grip = action;
}
for (const el of document.querySelectorAll("[data-grip]")) {
  el.addEventListener("pointerdown", () => gripHold(el.dataset.grip));
  for (const ev of ["pointerup", "pointerleave", "pointercancel"]) el.addEventListener(ev, () => gripHold(null));
}
// The gain in teleop's steps, on the slider the page sends.
function stepGain(d, min = 0) {
  const g = $("gain");
  g.value = Math.max(min, Math.min(1, Math.round((Number(g.value) + d) * 100) / 100));
  $("gain-value").textContent = g.value;
}
window.addEventListener("keydown", (ev) => {
  const k = ev.key.toLowerCase();
  if (keys[k]) held.set(`${keys[k][0]}:${keys[k][1]}:key${k}`, keys[k][1]);
  else if (k === "o" || k === "c") gripHold(k === "o" ? "open" : "close");
  else if (ev.repeat) return;  // the rest act once per press, as in teleop
  else if (k === " ") request("disarm");
  else if (k === "x") request("arm");
  else if (k === "+" || k === "=") stepGain(0.1);
  else if (modeKeys[k]) setMode(modeKeys[k]);
  else if (k === "-") stepGain(-0.1);
});
window.addEventListener("keyup", (ev) => {
  const k = ev.key.toLowerCase();
  if (keys[k]) held.delete(`${keys[k][0]}:${keys[k][1]}:key${k}`);
  else if (k === "o" || k === "c") gripHold(null);
});
window.addEventListener("blur", () => { held.clear(); gripHold(null); });

async function request(what) {
  const refused = what === "arm" && padRefusal();
  if (refused) { $("answer").textContent = refused; return; }
  $("answer").textContent = what + "...";
  const r = await post("/api/" + what);
  $("answer").textContent = r.message || (r.ok ? "ok" : "failed");
}
const modeKeys = { "1": "manual", "2": "depth-hold", "3": "heading-hold", "4": "stabilize" };
async function setMode(mode) {
  $("answer").textContent = mode + "...";
  const r = await post("/api/mode?mode=" + mode);
  $("answer").textContent = r.message || (r.ok ? "ok" : "failed");
}
for (const b of document.querySelectorAll("button[data-mode]")) b.addEventListener("click", () => setMode(b.dataset.mode));
$("arm").addEventListener("click", () => request("arm"));
$("disarm").addEventListener("click", () => request("disarm"));
$("gain").addEventListener("input", () => { $("gain-value").textContent = $("gain").value; });

// ---- the pilot token ----------------------------------------------------------------------
// Beyond localhost the server wants the pilot token (tools/tritonz/web_access.hpp): the sign-in
// sets a cookie that every request then carries. Until then nothing is posted, and video and
// telemetry start only if the server leaves them open.
const signIn = { needed: true, done: false };  // nothing posted before the server has said
// Each stream ends itself when refused (video on its 401, events closed by theirs); starting them
// again (after a sign-in, or once the server answers) starts only what is not running.
let videoRunning = false;
function startStreams() {
  if (!videoRunning) { videoRunning = true; readVideo().finally(() => { videoRunning = false; }); }
  if (!events) readEvents();
  if (!pad.mapping) readGamepadMapping();
}
function showSignIn(why) {
  signIn.needed = true;
  signIn.done = false;
  $("signin").hidden = false;
  $("signin-answer").textContent = why;
  $("token").focus();
}
$("signin").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const body = new URLSearchParams({ token: $("token").value });
  const r = await fetch("/api/login", { method: "POST", body, cache: "no-store" }).catch(() => null);
  const answer = r ? await r.json().catch(() => ({})) : { message: "server not answering" };
  if (r && r.ok) {
    signIn.done = true;
    $("signin").hidden = true;
    $("token").value = "";
    startStreams();
  } else {
    $("signin-answer").textContent = answer.message || "refused";
  }
});
// Asked at load, and again when the events stream was refused or the server did not answer.
function checkSession() {
  fetch("/api/session", { cache: "no-store" }).then((r) => r.json()).then((s) => {
    signIn.needed = s.token_needed;
    signIn.done = s.signed_in;
    window.tritonz.session = s;
    if (s.token_needed && !s.signed_in) showSignIn("this page drives the vehicle: sign in with the pilot token");
    if (!s.token_needed || s.signed_in || s.open_telemetry) startStreams();
  }).catch(() => setTimeout(checkSession, 1000));
}
checkSession();
