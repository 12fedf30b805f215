// The dashboard's page: a jobs list (#/) and a job page (#/jobs/ID), polled every 2 s from the
// coordinator's read-only JSON API (server/dashboard/routes.h), with Chart.js for the curves.
"use strict";

const kPollMs = 2000;
const kStates = {JOB_STATE_QUEUED: "QUEUED", JOB_STATE_RUNNING: "RUNNING",
  JOB_STATE_SUCCEEDED: "SUCCEEDED", JOB_STATE_FAILED: "FAILED", JOB_STATE_CANCELLED: "CANCELLED"};
let timer = null;
let view = null;  // what the current hash shows: {kind: "jobs"} or {kind: "job", id, ...}

async function api(path) {
  const reply = await fetch(path, {credentials: "same-origin"});
  const body = await reply.json();
  if (!reply.ok) throw new Error(`${path}: ${reply.status} ${body.error || ""}`);
  return body;
}

function stateOf(job) { return kStates[job.state] || "UNKNOWN"; }
function isFinal(job) { return ["SUCCEEDED", "FAILED", "CANCELLED"].includes(stateOf(job)); }
function number(x) {
  if (x === undefined || x === null) return "-";
  if (typeof x === "string") return x;  // "Infinity", "NaN" in protobuf's JSON
  const a = Math.abs(x);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(4).replace(/\.?0+e/, "e")
                                            : String(+x.toPrecision(6));
}
// An MRAC tuning job's fitness encodes its hard requirements (worker/sim/tuning.h): a genome
// that violates them by H in total scores kInfeasible · (1 + H), a feasible one its objective
// capped at kInfeasible. Above kInfeasible a fitness is a penalty: it reads as the violation H,
// as the CLI prints it (client/output/fitness_text.h). Benchmark fitness is a plain number.
const kInfeasible = 1e9;
function encodesViolation(spec) { return !!(spec && spec.mrac); }
function violationOf(fitness) {
  return typeof fitness === "number" && fitness > kInfeasible ? fitness / kInfeasible - 1 : null;
}
function fitnessText(spec, fitness) {
  const violation = encodesViolation(spec) ? violationOf(fitness) : null;
  return violation === null ? number(fitness) : `infeasible, violation ${number(violation)}`;
}
function bestText(job) {
  return job.generation === undefined ? "-" : fitnessText(job.spec, job.bestFitness);
}
function kindOf(spec) {
  if (spec.path) return "path";
  if (spec.benchmark) return "benchmark";
  return "MRAC tuning";
}
function progressOf(job) {
  if (job.spec && job.spec.path) {
    return `${(job.path && job.path.planned) || 0}/${(job.path && job.path.points) || "?"} points`;
  }
  const total = (job.spec && job.spec.stopping && job.spec.stopping.generations) || 0;
  if (job.generation === undefined) return `-/${total}`;
  // The polish's iterations follow the islands' last generation, polishFrom - 1.
  if (job.polishFrom >= 1 && job.polishFrom <= job.generation) {
    const islands = job.polishFrom - 1;
    return `${islands}/${total} + polish ${job.generation - islands}`;
  }
  return `${job.generation}/${total}`;
}
function cell(row, text, numeric) {
  const td = row.insertCell();
  td.textContent = text;
  if (numeric) td.className = "number";
  return td;
}
function setStatus(text) { document.getElementById("status").textContent = text; }
function show(id, visible) { document.getElementById(id).hidden = !visible; }

// ---- #/ : the jobs ----
async function refreshJobs() {
  const list = await api("/api/jobs");
  const body = document.querySelector("#jobs tbody");
  body.replaceChildren();
  for (const job of list.jobs || []) {
    const row = body.insertRow();
    const link = document.createElement("a");
    link.href = `#/jobs/${job.id}`;
    link.textContent = job.id;
    row.insertCell().append(link);
    cell(row, job.spec ? job.spec.name || "" : "");
    cell(row, job.spec ? kindOf(job.spec) : "?");
    cell(row, stateOf(job)).className = `state-${stateOf(job)}`;
    cell(row, progressOf(job), true);
    cell(row, bestText(job), true);
    cell(row, (job.updatedAt || "").replace("T", " ").replace(/\..*|Z/, ""));
  }
}

// ---- #/jobs/ID : one job ----
// The fitness per island on a log axis; for an MRAC tuning job, while an island's best is
// infeasible, its hard violation on an axis of its own (the right one) instead of the penalty.
function makeFitnessChart() {
  return new Chart(document.getElementById("fitness"), {
    type: "line",
    data: {labels: [], datasets: []},
    options: {animation: false, maintainAspectRatio: false, parsing: false, normalized: true,
      plugins: {title: {display: true, text: "best and mean fitness per island"}},
      scales: {x: {type: "linear", title: {display: true, text: "generation"},
        ticks: {precision: 0}},
      y: {type: "logarithmic", title: {display: true, text: "fitness"},
        ticks: {callback: (value) => number(value)}},
      violation: {type: "logarithmic", position: "right", display: "auto",
        title: {display: true, text: "hard violation of an infeasible best"},
        grid: {drawOnChartArea: false}, ticks: {callback: (value) => number(value)}}}},
  });
}

const kColors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
  "#7f7f7f"];

// Island i's dataset of `what` ("best", "mean" or "violation"), made on first use.
function datasetOf(chart, i, what) {
  const key = `${i} ${what}`;
  let dataset = chart.data.datasets.find((d) => d.key === key);
  if (!dataset) {
    const color = kColors[i % kColors.length];
    dataset = {key, label: `island ${i} ${what === "violation" ? "best's violation" : what}`,
      data: [], borderColor: color, backgroundColor: color, pointRadius: 0,
      borderWidth: what === "mean" ? 1 : 2,
      borderDash: what === "mean" ? [6, 4] : what === "violation" ? [2, 2] : [],
      yAxisID: what === "violation" ? "violation" : "y"};
    chart.data.datasets.push(dataset);
  }
  return dataset;
}

// Appends generations to the chart: per island a solid best and a dashed mean; with `encoded`
// (an MRAC tuning job) penalties are left off the fitness axis, and an infeasible best's
// violation is dotted on the violation axis.
function addGenerations(chart, generations, encoded) {
  if (encoded) {
    chart.options.plugins.title.text =
        "best and mean fitness per island; dotted, on the right: an infeasible best's violation";
  }
  for (const g of generations) {
    for (const island of g.islands || []) {
      const i = island.island || 0;
      const x = g.generation || 0;
      const fitness = (value) => value > 0 && !(encoded && violationOf(value) !== null);
      // A log axis takes positive values only.
      if (fitness(island.best)) datasetOf(chart, i, "best").data.push({x, y: island.best});
      if (fitness(island.mean)) datasetOf(chart, i, "mean").data.push({x, y: island.mean});
      const violation = encoded ? violationOf(island.best) : null;
      if (violation > 0) datasetOf(chart, i, "violation").data.push({x, y: violation});
    }
  }
  chart.update();
  // How many generations the chart holds, for whoever reads the page (the tests do).
  const box = document.getElementById("fitness-box");
  box.dataset.generations = String(+(box.dataset.generations || 0) + generations.length);
}

// The best's genes in problem units, six to a row (a joint's Kp1..Kp6 side by side).
function fillGenes(best) {
  const body = document.querySelector("#genes tbody");
  body.replaceChildren();
  let row = null;
  (best.gains || []).forEach((value, i) => {
    if (i % 6 === 0) row = body.insertRow();
    cell(row, (best.geneNames || [])[i] || `gene ${i + 1}`).className = "gene";
    cell(row, number(value), true);
  });
  show("genes-title", true);
  show("genes", true);
}

function fillValidation(validation) {
  const body = document.querySelector("#validation tbody");
  body.replaceChildren();
  for (const r of validation.rows || []) {
    const row = body.insertRow();
    cell(row, `${r.scenario} ${number(r.durationS)} s`);
    cell(row, (r.actuators || "").replace("ACTUATOR_MODE_", "").toLowerCase());
    cell(row, r.variantName || "nominal");
    cell(row, number(r.J), true);
    cell(row, number(Math.max(...(r.peakTorque || [0]))), true);
    cell(row, number(r.overshoot || 0), true);
    cell(row, number(r.settlingS || 0), true);
    cell(row, r.diverged ? "diverged" : r.stiff ? "stiff" : "");
  }
  show("validation-title", true);
  show("validation", true);
}

// The two axes along which the targets spread most: a built-in path lies in the y-z plane.
function planeOf(waypoints) {
  const span = (axis) => {
    const values = waypoints.map((w) => (w.target && w.target[axis]) || 0);
    return values.length ? Math.max(...values) - Math.min(...values) : 0;
  };
  return ["x", "y", "z"].sort((a, b) => span(b) - span(a)).slice(0, 2).sort();
}

function fillPath(path, state) {
  const [u, v] = planeOf(path.waypoints || []);
  const mm = (p) => ({x: 1e3 * ((p && p[u]) || 0), y: 1e3 * ((p && p[v]) || 0)});
  const body = document.querySelector("#waypoints tbody");
  body.replaceChildren();
  for (const w of path.waypoints || []) {
    const row = body.insertRow();
    cell(row, w.index, true);
    cell(row, ["x", "y", "z"].map((a) => number(1e3 * ((w.target && w.target[a]) || 0))).join(", "));
    cell(row, number(1e3 * (w.positionErrorM || 0)), true);
    cell(row, number(w.maxTorqueRatio || 0), true);
    cell(row, w.generations || 0, true);
  }
  show("waypoints-title", true);
  show("waypoints", true);
  show("path-box", true);
  const datasets = [
    {label: "waypoints (target)", data: (path.waypoints || []).map((w) => mm(w.target)),
      showLine: false, pointRadius: 3, borderColor: "#1f77b4", backgroundColor: "#1f77b4"},
    {label: "reached", data: (path.waypoints || []).map((w) => mm(w.reached)), showLine: false,
      pointRadius: 2, pointStyle: "crossRot", borderColor: "#d62728"},
    {label: "tracked flange", data: (path.track || []).map((s) => mm(s.actual)), showLine: true,
      pointRadius: 0, borderWidth: 1, borderColor: "#2ca02c"},
  ];
  if (!state.pathChart) {
    state.pathChart = new Chart(document.getElementById("path"), {
      type: "scatter", data: {datasets},
      options: {animation: false, maintainAspectRatio: false,
        plugins: {title: {display: true, text: `flange path, ${u}-${v} plane (mm)`}},
        scales: {x: {title: {display: true, text: `${u} (mm)`}},
          y: {title: {display: true, text: `${v} (mm)`}}}}});
  } else {
    state.pathChart.data.datasets = datasets;
    state.pathChart.update();
  }
}

function fillEvents(events) {
  const list = document.getElementById("events");
  list.replaceChildren();
  for (const e of (events.events || []).reverse()) {  // the newest first
    const item = document.createElement("li");
    item.textContent = `${(e.time || "").replace("T", " ").replace(/\..*|Z/, "")}  ${e.message}`;
    list.append(item);
  }
}

async function refreshJob(state) {
  const job = await api(`/api/jobs/${state.id}`);
  document.getElementById("job-title").textContent =
      `job ${job.id}${job.spec && job.spec.name ? ` (${job.spec.name})` : ""}`;
  const summary = document.getElementById("job-summary");
  summary.textContent = `${job.spec ? kindOf(job.spec) : "?"} · ${stateOf(job)} · ` +
      `${progressOf(job)} · best ${bestText(job)}`;
  summary.className = `state-${stateOf(job)}`;
  document.getElementById("job-reason").textContent = job.reason || "";
  const path = job.spec && job.spec.path;
  show("fitness-box", !path);
  if (path) {
    fillPath(await api(`/api/jobs/${state.id}/path`), state);
  } else if (job.generation !== undefined && state.next <= job.generation) {
    // Only the generations committed since the last poll.
    let from = state.next;
    while (from <= job.generation) {
      const page = await api(`/api/jobs/${state.id}/generations?from=${from}`);
      const generations = page.generations || [];
      if (generations.length === 0) break;
      addGenerations(state.chart, generations, encodesViolation(job.spec));
      from = generations[generations.length - 1].generation + 1;
      if (!page.nextGeneration) break;
    }
    state.next = from;
    fillGenes(await api(`/api/jobs/${state.id}/best`));
  }
  if (stateOf(job) === "SUCCEEDED" && !path && !(job.spec && job.spec.benchmark) &&
      !state.validated) {
    try {
      fillValidation(await api(`/api/jobs/${state.id}/validation`));
      state.validated = true;
    } catch (e) {
      // A job without a stored validation (e.g. a multi-objective one): no table.
    }
  }
  fillEvents(await api(`/api/jobs/${state.id}/events`));
  return isFinal(job);
}

// ---- routing and polling ----
async function tick() {
  try {
    const done = view.kind === "jobs" ? (await refreshJobs(), false) : await refreshJob(view);
    setStatus(done ? "ended" : `updated ${new Date().toLocaleTimeString()}`);
    if (!done) timer = setTimeout(tick, kPollMs);
  } catch (e) {
    setStatus(e.message);
    timer = setTimeout(tick, kPollMs);
  }
}

function route() {
  clearTimeout(timer);
  if (view && view.chart) view.chart.destroy();
  if (view && view.pathChart) view.pathChart.destroy();
  const match = location.hash.match(/^#\/jobs\/(\d+)$/);
  show("jobs-view", !match);
  show("job-view", !!match);
  for (const id of ["genes-title", "genes", "validation-title", "validation", "waypoints-title",
    "waypoints", "path-box"]) {
    show(id, false);
  }
  document.getElementById("fitness-box").dataset.generations = "0";
  view = match ? {kind: "job", id: match[1], next: 0, chart: makeFitnessChart()} : {kind: "jobs"};
  tick();
}

window.addEventListener("hashchange", route);
// Opened as /?token=TOKEN: the cookie holds the token now; the address bar need not show it.
if (location.search) history.replaceState(null, "", location.pathname + location.hash);
route();
