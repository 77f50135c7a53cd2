// solspace report page. Reads the JSON embedded in #solspace-data (written by
// `solspace run` / `solspace report`) and draws tables and Plotly charts.
// No network access: Plotly is embedded in the same page.
(function () {
  "use strict";

  const data = JSON.parse(document.getElementById("solspace-data").textContent);
  const problem = data.problem;
  const vars = problem.variables;
  const app = document.getElementById("app");

  // ---------- small helpers ----------
  const { el, num, pct, webgl, svgPointLimit, scatterTypeFor } = window.solspaceUi;
  function table(headers, rows, numericCols) {
    const numeric = new Set(numericCols || []);
    // wide tables scroll sideways instead of squeezing their last columns
    return el("div", { class: "table-wrap" }, el("table", {},
      el("thead", {}, el("tr", {}, headers.map((h, i) => el("th", numeric.has(i) ? { class: "num" } : {}, h)))),
      el("tbody", {}, rows.map(r => el("tr", {}, r.map((c, i) => {
        if (c instanceof Node) return el("td", numeric.has(i) ? { class: "num" } : {}, c);
        return el("td", numeric.has(i) ? { class: "num" } : {}, c === null || c === undefined ? "–" : String(c));
      }))))));
  }
  function mark(ok) { return el("span", { class: ok ? "pass" : "fail" }, ok ? "✔ pass" : "✘ fail"); }
  function unitOf(name) {
    const v = vars.find(x => x.name === name);
    if (v) return v.unit;
    const q = problem.qois.find(x => x.name === name);
    return q ? q.unit : "";
  }
  function label(name) { const u = unitOf(name); return u ? `${name} [${u}]` : name; }
  function stepsOf(kind) { return data.steps.filter(s => s.kind === kind && s.status !== "failed"); }
  function lastStep(kind) { const s = stepsOf(kind); return s.length ? s[s.length - 1] : null; }
  const sections = [];
  function section(id, title, ...content) {
    sections.push([id, title]);
    return el("section", { id }, el("h2", {}, title), ...content);
  }


  const svgButton = {
    name: "Download as SVG",
    icon: Plotly.Icons.camera,
    click: gd => Plotly.downloadImage(gd, { format: "svg", filename: gd.id || "solspace-plot" }),
  };
  const plotConfig = { responsive: true, displaylogo: false, modeBarButtonsToAdd: [svgButton],
                       toImageButtonOptions: { format: "png", scale: 2 } };
  const plots = [];
  // A plot to draw: with the page (into `plots`) or later (into `list`).
  function plot(id, traces, layout, cls, list) {
    const div = el("div", { id, class: "plot" + (cls ? " " + cls : "") });
    (list || plots).push([div, traces, Object.assign({ margin: { l: 70, r: 20, t: 36, b: 56 }, hovermode: "closest",
                                             legend: { orientation: "h", y: -0.2 } }, layout)]);
    return div;
  }

  // ---------- classes of sampled designs ----------
  // good, failed, or bad labelled by the requirement groups it violates.
  const groupOfQoi = {};
  for (const r of problem.requirements) groupOfQoi[r.qoi] = r.group;
  const groups = [...new Set(problem.requirements.map(r => r.group))];
  const palette = ["#d62728", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"];
  const classColor = { good: "#2ca02c", failed: "#7f7f7f" };
  groups.forEach((g, i) => { classColor["violates " + g] = palette[i % palette.length]; });
  const multiColor = "#6b3fa0";
  function classOf(good, violated, status) {
    if (status === "failed") return "failed";
    if (good === 1 || good === true) return "good";
    const gs = [...new Set(String(violated || "").split(";").filter(Boolean).map(q => groupOfQoi[q] || q))];
    gs.sort((a, b) => groups.indexOf(a) - groups.indexOf(b));
    return "violates " + gs.join(" & ");
  }
  function colorOf(cls) { return classColor[cls] || multiColor; }

  // ---------- header ----------
  const run = data.run;
  const totalEvals = run.steps.reduce((a, s) => a + (s.evaluations || 0), 0);
  app.appendChild(el("header", { class: "top" },
    el("h1", {}, data.title),
    el("div", { class: "sub" },
      `${problem.name} · ${problem.source} · solspace ${run.solspace_version} · seed ${run.seed} · ` +
      `${totalEvals.toLocaleString("en")} evaluations · ${num(run.wall_s || 0, 3)} s`)));
  const nav = el("nav", { class: "toc" });
  app.appendChild(nav);
  const main = el("main", {});
  app.appendChild(main);

  // ---------- problem ----------
  main.appendChild(section("problem", "Problem",
    problem.description ? el("p", {}, problem.description) : null,
    el("h3", {}, "Design variables"),
    table(["variable", "unit", "lower", "upper", "reference", "description"],
      vars.map(v => [v.name, v.unit, num(v.lower), num(v.upper), num(v.reference), v.description]), [2, 3, 4]),
    el("h3", {}, "Requirements"),
    table(["id", "requirement", "unit", "group"],
      problem.requirements.map(r => [r.id, r.text, unitOf(r.qoi), r.group]))));

  // ---------- named designs ----------
  const evalStep = lastStep("evaluate");
  if (evalStep && evalStep.files["designs.json"]) {
    const list = evalStep.files["designs.json"];
    main.appendChild(section("designs", "Named designs",
      designTable(list)));
  }

  function designTable(list) {
    const headers = ["design", ...vars.map(v => v.name), ...problem.qois.map(q => q.name), "result"];
    const rows = list.map(d => [d.name, ...vars.map(v => num(d.design[v.name])),
      ...problem.qois.map(q => num(d.qoi[q.name])),
      d.status === "failed" ? el("span", { class: "fail" }, "failed: " + d.error) :
        d.good ? el("span", { class: "pass" }, "good") : el("span", { class: "fail" }, "violates " + d.violated.join(", "))]);
    const numeric = [];
    for (let i = 1; i < headers.length - 1; i++) numeric.push(i);
    return table(headers, rows, numeric);
  }

  // ---------- boxes ----------
  const boxStep = lastStep("box");
  const boxFile = boxStep ? boxStep.files["box.json"] : null;
  function boxRanges(vj) { return vars.map(v => vj && vj[v.name] ? [vj[v.name].lower, vj[v.name].upper] : [v.lower, v.upper]); }
  const solBox = boxFile ? { name: "solspace", ranges: boxRanges(boxFile.variables), style: { color: "#111", width: 2.5, dash: "solid" } } : null;
  const boxStyles = [{ color: "#e07b00", dash: "dash" }, { color: "#7b2cbf", dash: "dot" }, { color: "#00838f", dash: "dashdot" }];
  const compareBoxes = problem.boxes.map((b, i) => ({ name: b.name, ranges: boxRanges(b.variables),
    style: Object.assign({ width: 2 }, boxStyles[i % boxStyles.length]) }));
  const allBoxes = (solBox ? [solBox] : []).concat(compareBoxes);
  // The 2-D solution space (the space2d step): a polygon in its pair's plot,
  // and in every other plot the rectangle of the intervals (for a grouped
  // variable its polygon's range), which is the space's projection there.
  const spaceStep = lastStep("space2d");
  const spaceFile = spaceStep ? spaceStep.files["space.json"] : null;
  const solSpace = spaceFile ? { name: "2-D space", ranges: boxRanges(spaceFile.variables),
    groups: (spaceFile.groups || []).map(g => ({ xi: vars.findIndex(v => v.name === g.variables[0]),
                                                 yi: vars.findIndex(v => v.name === g.variables[1]), vertices: g.vertices })),
    style: { color: "#e6007e", width: 2.5, dash: "solid" } } : null;
  function spaceShape(xi, yi) {
    const g = solSpace.groups.find(g => (g.xi === xi && g.yi === yi) || (g.xi === yi && g.yi === xi));
    const common = { xref: "x", yref: "y", line: solSpace.style, name: solSpace.name, fillcolor: "rgba(230,0,126,0.06)" };
    if (!g) return Object.assign({ type: "rect", x0: solSpace.ranges[xi][0], x1: solSpace.ranges[xi][1],
                                   y0: solSpace.ranges[yi][0], y1: solSpace.ranges[yi][1] }, common);
    const pts = g.vertices.map(v => g.xi === xi ? v : [v[1], v[0]]);
    return Object.assign({ type: "path", path: "M " + pts.map(v => `${v[0]},${v[1]}`).join(" L ") + " Z" }, common);
  }

  // ---------- solution-space projections ----------
  // Two views of the same pairs. Selective projections of the computed box
  // (the paper's Figures 10 and 11; the box step's projections.csv): per
  // pair, x and y over their whole ranges and every other variable inside the
  // box, so good and bad designs separate. The design-space sample (the
  // sample step's samples.csv): every variable varies, so they overlap.
  const classOrder = ["good", ...groups.map(g => "violates " + g)];
  function byClassOrder(a, b) {
    const ia = classOrder.indexOf(a), ib = classOrder.indexOf(b);
    return (ia < 0 ? 90 : ia) - (ib < 0 ? 90 : ib) || a.localeCompare(b);
  }
  // The rows of a CSV's columns as classes and hover texts.
  function sampleRows(cols, n) {
    const classes = [], hover = [];
    for (let i = 0; i < n; i++) {
      classes.push(classOf(cols.good[i], cols.violated[i], cols.status[i]));
      const lines = [`<b>design ${cols.id[i]}</b> (${classes[i]})`];
      for (const v of vars) lines.push(`${v.name} = ${num(cols[v.name][i], 5)} ${v.unit}`);
      for (const q of problem.qois) if (cols[q.name]) lines.push(`${q.name} = ${num(cols[q.name][i], 4)} ${q.unit}`);
      hover.push(lines.join("<br>"));
    }
    return { cols, classes, hover };
  }
  function namedDesignsTrace(xv, yv) {
    // Named designs that coincide in this projection share one labelled marker.
    const spots = new Map();
    for (const d of problem.designs.filter(d => d.name !== "")) {
      const key = `${d.values[xv.name]}|${d.values[yv.name]}`;
      if (!spots.has(key)) spots.set(key, { x: d.values[xv.name], y: d.values[yv.name], names: [] });
      spots.get(key).names.push(d.name);
    }
    const designs = [...spots.values()];
    return { type: "scatter", mode: "markers+text", name: "named designs", x: designs.map(d => d.x),
             y: designs.map(d => d.y), text: designs.map(d => d.names.join(", ")), textposition: "top right",
             marker: { size: 9, color: "#000", symbol: "diamond-open", line: { width: 2 } },
             hovertemplate: "%{text}<br>" + xv.name + " = %{x}<br>" + yv.name + " = %{y}<extra></extra>",
             showlegend: false };
  }
  // The classes of a view, with their colours, above its plots: one legend
  // for all of them, since the pairs of a selective view hold different designs.
  function classLegend(classes) {
    const present = [...new Set(classes)].sort(byClassOrder);
    return el("div", { class: "class-legend" },
      ...present.map(c => el("span", {}, el("span", { class: "swatch", style: `background:${colorOf(c)}` }), c)),
      el("span", {}, el("span", { class: "swatch named" }), "named designs"));
  }
  // One projection plot of the rows `idx` of `rows` (sampleRows) into `list`.
  function projectionPlot(id, title, rows, idx, xi, yi, list) {
    const xv = vars[xi], yv = vars[yi], { cols, classes, hover } = rows;
    const present = [...new Set(idx.map(i => classes[i]))].sort(byClassOrder);
    // bad classes first, so the good designs are drawn on top of them
    const traces = [...present].reverse().map(cls => {
      const mine = idx.filter(i => classes[i] === cls);
      return { type: scatterTypeFor(idx.length), mode: "markers", name: cls, x: mine.map(i => cols[xv.name][i]),
               y: mine.map(i => cols[yv.name][i]), text: mine.map(i => hover[i]), hovertemplate: "%{text}<extra></extra>",
               marker: { size: cls === "good" ? 5 : 4, color: colorOf(cls), opacity: cls === "good" ? 0.9 : 0.5 },
               showlegend: false };
    });
    traces.push(namedDesignsTrace(xv, yv));
    const shapes = allBoxes.map(b => ({ type: "rect", xref: "x", yref: "y", x0: b.ranges[xi][0], x1: b.ranges[xi][1],
                                        y0: b.ranges[yi][0], y1: b.ranges[yi][1], line: b.style, name: b.name,
                                        fillcolor: "rgba(0,0,0,0)" }));
    const annotations = allBoxes.map(b => ({ x: b.ranges[xi][1], y: b.ranges[yi][1], xref: "x", yref: "y", text: b.name,
                                             showarrow: false, xanchor: "right", yanchor: "bottom",
                                             font: { size: 11, color: b.style.color } }));
    if (solSpace) {
      shapes.push(spaceShape(xi, yi));
      annotations.push({ x: solSpace.ranges[xi][0], y: solSpace.ranges[yi][0], xref: "x", yref: "y", text: solSpace.name,
                         showarrow: false, xanchor: "left", yanchor: "top", font: { size: 11, color: solSpace.style.color } });
    }
    return plot(id, traces, {
      title: { text: title, font: { size: 14 } },
      xaxis: { title: { text: label(xv.name) }, range: [xv.lower, xv.upper] },
      yaxis: { title: { text: label(yv.name) }, range: [yv.lower, yv.upper] }, shapes, annotations,
      margin: { l: 70, r: 20, t: 36, b: 48 } }, null, list);
  }
  const boxesNote = `Boxes: ${allBoxes.map(b => b.name + (b === solBox ? " (computed, solid)" : " (given, dashed)")).join(", ") || "none"}.`;
  const views = [];
  const projFile = boxStep && boxStep.files["projections.csv"];
  const projPairs = projFile && boxStep.summary.projections ? boxStep.summary.projections : [];
  if (projPairs.length) {
    const rows = sampleRows(projFile.columns, projFile.rows);
    const grid = el("div", { class: "grid" }), list = [];
    let shown = 0, good = 0;
    projPairs.forEach(pr => {
      const idx = [];
      for (let i = 0; i < projFile.rows; i++) if (projFile.columns.pair[i] === `${pr.x}/${pr.y}`) idx.push(i);
      shown += idx.length;
      good += idx.filter(i => rows.classes[i] === "good").length;
      const xi = vars.findIndex(v => v.name === pr.x), yi = vars.findIndex(v => v.name === pr.y);
      grid.appendChild(projectionPlot(`projection-${pr.x}-${pr.y}`, `${pr.y} over ${pr.x}: ${pr.good} of ${pr.designs} good`,
                                      rows, idx, xi, yi, list));
    });
    grid.prepend(classLegend(rows.classes));
    const cut = projFile.rows < projFile.total_rows ? ` The page holds the first ${shown.toLocaleString("en")} of ` +
      `${projFile.total_rows.toLocaleString("en")} (max_points); all are in the step's projections.csv.` : "";
    views.push({ key: "selective", label: "Selective (computed box)", grid, list, note: el("p", { class: "legend-note" },
      `Selective projections of the computed box (step '${boxStep.name}'): ${projPairs[0].designs.toLocaleString("en")} ` +
      `designs per plot, ${good.toLocaleString("en")} of ${shown.toLocaleString("en")} good. Each plot: x and y over their ` +
      `whole ranges, every other variable inside the computed box, so a plot shows exactly what the box's other ` +
      `intervals allow: a design inside the rectangle is a design of the box (any colour but green there is a bad ` +
      `design inside it), and where the box cannot grow its edges touch bad ones. ` +
      `${boxesNote}${compareBoxes.length ? " A given box is drawn for comparison only: its own other intervals would give other colours." : ""}` +
      `${vars.length === 2 ? " With two variables there is no other variable: each plot samples the whole design space." : ""}${cut}`) });
  }
  const sampleStep = lastStep("sample");
  if (sampleStep && sampleStep.files["samples.csv"]) {
    const f = sampleStep.files["samples.csv"], n = f.rows;
    const rows = sampleRows(f.columns, n);
    const all = [...Array(n).keys()];
    const grid = el("div", { class: "grid" }), list = [];
    data.pairs.forEach(([xi, yi]) => {
      grid.appendChild(projectionPlot(`sample-${vars[xi].name}-${vars[yi].name}`, `${vars[yi].name} over ${vars[xi].name}`,
                                      rows, all, xi, yi, list));
    });
    grid.prepend(classLegend(rows.classes));
    views.push({ key: "sample", label: "Design-space sample", grid, list, note: el("p", { class: "legend-note" },
      `${n.toLocaleString("en")} sampled designs (${sampleStep.summary.method}): ` +
      `${sampleStep.summary.good} good, ${sampleStep.summary.bad} bad, ${sampleStep.summary.failed} failed. ${boxesNote} ` +
      `Each plot is a projection: a point is one ${vars.length}-D design seen from two of its variables, so good and bad ` +
      `points can overlap; a box is the same in every plot.`) });
  }
  if (views.length) {
    // One view at a time; a view's plots are drawn when it is first shown
    // (a hidden plot has no size, and WebGL contexts are few).
    const bar = el("div", { class: "view-toggle", role: "group", "aria-label": "projection view" });
    const sec = section("solution-space", "Solution-space projections", ...(views.length > 1 ? [bar] : []),
                        ...views.flatMap(v => [v.note, v.grid]));
    const show = key => {
      for (const v of views) {
        const on = v.key === key;
        v.note.hidden = v.grid.hidden = !on;
        if (v.button) v.button.setAttribute("aria-pressed", String(on));
        if (on && v.drawn === false) {
          for (const [div, traces, layout] of v.list) Plotly.newPlot(div, traces, layout, plotConfig);
          v.drawn = true;
        }
      }
      sec.setAttribute("data-view", key);
    };
    for (const v of views) {
      v.button = el("button", { type: "button", "data-view": v.key }, v.label);
      v.button.addEventListener("click", () => show(v.key));
      bar.appendChild(v.button);
      v.drawn = false;
    }
    // The first view is drawn with the page's other plots.
    plots.push(...views[0].list);
    views[0].drawn = true;
    show(views[0].key);
    main.appendChild(sec);
  }

  // ---------- surrogate accuracy (Table 5 and Figure 10 style) ----------
  const surrogates = stepsOf("surrogate");
  if (surrogates.length) {
    const content = [];
    for (const s of surrogates) {
      const cv = s.summary.cross_validation;
      content.push(el("h3", {}, `Surrogate '${s.name}': ${s.summary.model}, ${s.summary.rows} rows` +
        (s.summary.skipped ? ` (${s.summary.skipped} skipped)` : "")));
      content.push(el("p", { class: "note" }, s.summary.options));
      if (!cv) { content.push(el("p", {}, "No cross-validation was run.")); continue; }
      content.push(table(["QoI", "unit", "RMSE", "R²", "max error"],
        s.summary.qois.map(q => [q, unitOf(q), num(cv.qoi[q].rmse, 4), num(cv.qoi[q].r2, 5), num(cv.qoi[q].max_error, 4)]), [2, 3, 4]));
      const m = cv.misclassification;
      if (m) {
        const per = Object.entries(m.by_requirement).map(([k, x]) => `${k}: ${pct(x, 2)}`).join(", ");
        content.push(el("div", { class: "statement " + (m.false_good ? "bad" : "good") },
          el("b", {}, `${s.summary.folds}-fold cross-validation: `),
          `${pct(m.rate, 2)} of the designs get the wrong class (${m.false_good} predicted good but bad, ${m.false_bad} predicted bad but good); per requirement ${per}.`));
      }
      const f = s.files["cv.csv"];
      if (!f) continue;
      const cols = f.columns;
      const grid = el("div", { class: "grid" });
      for (const q of s.summary.qois) {
        const t = cols[q], pr = cols[q + "_predicted"];
        const lo = Math.min(...t, ...pr), hi = Math.max(...t, ...pr);
        const shapes = [{ type: "line", x0: lo, x1: hi, y0: lo, y1: hi, line: { color: "#555", width: 1 } }];
        for (const r of problem.requirements.filter(r => r.qoi === q))
          for (const lim of [r.min, r.max]) if (lim !== null && lim !== undefined) {
            shapes.push({ type: "line", x0: lim, x1: lim, y0: lo, y1: hi, line: { color: "#c0392b", dash: "dash", width: 1 } });
            shapes.push({ type: "line", x0: lo, x1: hi, y0: lim, y1: lim, line: { color: "#c0392b", dash: "dash", width: 1 } });
          }
        grid.appendChild(plot(`parity-${s.name}-${q}`, [{ type: scatterTypeFor(t.length), mode: "markers", name: q, x: t, y: pr,
            text: cols.line.map(l => `line ${l}`), hovertemplate: `%{text}<br>true %{x:.4g}<br>predicted %{y:.4g}<extra></extra>`,
            marker: { size: 4, color: "#1f77b4", opacity: 0.6 }, showlegend: false }], {
          title: { text: `${q}: out-of-fold predicted against true`, font: { size: 14 } },
          xaxis: { title: { text: "true " + label(q) } }, yaxis: { title: { text: "predicted " + label(q) } }, shapes }));
      }
      content.push(grid, el("p", { class: "note" },
        "Each point is one sampled design, predicted by a surrogate trained without it. Dashed lines: requirement limits; " +
        "points in the off-diagonal quadrants they form are misclassified."));
    }
    main.appendChild(section("surrogate", "Surrogate accuracy", ...content));
  }

  // ---------- component requirements (Table 6) ----------
  if (boxFile) {
    const rows = vars.map((v, i) => {
      const r = solBox.ranges[i];
      const row = [v.name, v.unit, num(r[0], 4), num(r[1], 4), pct((r[1] - r[0]) / (v.upper - v.lower))];
      for (const b of compareBoxes) {
        const c = b.ranges[i];
        row.push(`${num(c[0], 4)} … ${num(c[1], 4)}`, pct((c[1] - c[0]) / (v.upper - v.lower)));
      }
      return row;
    });
    const headers = ["variable", "unit", "lower limit", "upper limit", "width (% of range)"];
    for (const b of compareBoxes) headers.push(`${b.name}: range`, `${b.name}: width`);
    main.appendChild(section("requirements", "Component requirements",
      el("p", { class: "note" }, "The solution box as independent component requirements: every design with each variable in its range meets every system requirement. Widths are a share of each variable's design-space range."),
      table(headers, rows, [2, 3, 4])));
  }

  // Counts (iterations, evaluations) on an axis: a short range gets a tick per
  // whole number, where Plotly would put ticks at 0.5.
  function wholeTicks(xs) {
    const top = xs && xs.length ? Math.max(...xs) : 0;
    return top <= 12 ? { dtick: 1, tickformat: "d" } : { tickformat: "d" };
  }

  // ---------- box history and statements ----------
  if (boxFile) {
    const h = boxFile.history || [];
    const it = h.map(x => x.iteration);
    const phaseOf = h.map(x => x.phase);
    const traces = [
      { type: "scatter", mode: "lines+markers", name: "volume fraction", x: it, y: h.map(x => x.volume_fraction),
        text: phaseOf, hovertemplate: "iteration %{x} (%{text})<br>volume fraction %{y:.3g}<extra></extra>" },
      { type: "scatter", mode: "lines+markers", name: "good fraction", x: it, y: h.map(x => x.good_fraction), yaxis: "y2",
        text: phaseOf, hovertemplate: "iteration %{x} (%{text})<br>good fraction %{y:.3f}<extra></extra>" },
    ];
    const content = [plot("box-history", traces, {
      title: { text: "Box optimisation history", font: { size: 14 } },
      xaxis: { title: { text: "iteration" }, ...wholeTicks(it) }, yaxis: { title: { text: "volume fraction" }, type: "log", exponentformat: "power" },
      yaxis2: { title: { text: "good fraction of the iteration's samples" }, overlaying: "y", side: "right", range: [0, 1.05],
        tickmode: "linear", tick0: 0, dtick: 0.2, showgrid: false },
      margin: { l: 70, r: 80, t: 36, b: 56 } }, "wide")];
    content.push(boxStatement(boxFile, `Box computation (step '${boxStep.name}')`));
    // Each verification under the box it checked: the drawn box's first,
    // then those of other box steps or given boxes, named.
    const verifications = stepsOf("verify").filter(v => v.files["verify.json"]);
    const ofDrawn = v => v.files["verify.json"].box_step === boxStep.name;
    for (const v of verifications.filter(ofDrawn))
      content.push(verificationStatement(v.files["verify.json"], "Independent verification of this box"));
    for (const v of verifications.filter(v => !ofDrawn(v))) {
      const f = v.files["verify.json"];
      content.push(verificationStatement(f, `Verification '${v.name}' of ` +
        (f.box_step ? `the box of step '${f.box_step}' (not drawn)` : `box '${f.name}'`)));
    }
    main.appendChild(section("box", "Solution box: computation and verification", ...content));
  }

  if (spaceFile) {
    const sf = spaceFile, ver = sf.verification;
    const ratio = sf.volume_fraction / sf.start_volume_fraction;
    // Good only when the mode's own claim holds: certified, or (probabilistic) the purity statement.
    const probabilistic = sf.mode === "probabilistic", holds = probabilistic ? sf.converged : sf.certified;
    const claim = probabilistic
      ? (sf.converged ? `The purity statement holds: P(a ≥ ${sf.purity.target}) = ${num(sf.purity.probability, 3)} (probabilistic mode: no worst-case search).`
        : `The purity statement does not hold: ${sf.message || "P(a ≥ target) below the confidence"}.`)
      : (sf.certified ? "Certified (worst-case search over the vertices, edges and intervals)." : `NOT certified: ${sf.message}`);
    const content = [el("div", { class: "statement " + (holds ? "good" : "bad") },
      el("b", {}, `2-D solution space (step '${spaceStep.name}'): `),
      `volume fraction ${num(sf.volume_fraction, 3)} of the design space against the box's ${num(sf.start_volume_fraction, 3)}: ` +
      `${num(ratio, 4)} times the box, from ${sf.evaluations.toLocaleString("en")} evaluations. Polygons (at most ${sf.max_vertices} vertices) for ` +
      sf.groups.map(g => `(${g.variables.join(", ")})`).join(", ") + "; intervals for the other variables. " +
      `Sampled purity: ${sf.purity.good} of ${sf.purity.samples} fresh samples good. ` + claim + reserveNote(sf.margin_reserve))];
    if (ver) content.push(verificationStatement(ver, "Independent verification of the 2-D space"));
    content.push(el("p", { class: "note" }, "The projection plots above draw the polygon (magenta) in its pair's plot and the intervals' rectangle in the others. docs/solution-spaces-2d.md explains the algorithm."));
    main.appendChild(section("space2d", "Two-dimensional solution space", ...content));
  }

  function boxStatement(b, title) {
    const p = b.purity || {};
    const w = b.worst_case || {};
    const certifying = b.mode === "certified" || b.mode === "frugal";
    const ok = !w.violates && (!certifying || b.certified);
    const lines = [el("b", {}, title + ": "),
      `mode ${b.mode}, ${(b.evaluations || 0).toLocaleString("en")} evaluations; volume fraction ${num(b.volume_fraction, 3)} of the design space. `,
      p.samples !== undefined ? `Sampled purity: ${p.good} of ${p.samples} fresh samples good; P(purity ≥ ${p.target}) at ${pct(p.confidence, 0)} confidence: lower bound ${num(p.lower_bound, 4)}. ` : "",
      w.evaluations !== undefined ? (w.violates ? `Worst-case search (${w.evaluations} evaluations) found a violating design.` :
        `Worst-case search (${w.evaluations} evaluations) found no violation.`) : ""];
    const rs = b.retained_solution_space;
    if (rs && rs.share !== null && rs.share !== undefined) lines.push(` Retained solution space: ${pct(rs.share)} of the good designs of the design space lie in the box.`);
    if (certifying) lines.push(b.certified ? " Certified." : ` NOT certified: ${b.message}`);
    if (b.options) lines.push(reserveNote(b.options.margin_reserve));
    const ph = b.phases;
    if (ph) {
      const f = b.frugal;
      const named = [["start", "start"], ["explore", f ? "first sample and GP-chosen rounds" : "exploration"], ["consolidate", "consolidation"],
        ["certify", "worst-case search"], ["refine", "refinement"], ["statement", "fresh statement sample"]];
      const parts = named.filter(([k]) => ph[k] && ph[k].evaluations > 0).map(([k, label]) => `${label} ${ph[k].evaluations.toLocaleString("en")}`);
      lines.push(` ${f ? "True-model evaluations" : "Evaluations"} per phase: ${parts.join(", ")}.`);
      if (f) lines.push(` Frugal mode: ${f.rounds} rounds of Gaussian processes (${f.gp_points} training points, ${f.surrogate_evaluations.toLocaleString("en")} GP predictions) chose where to evaluate; both statements rest on true evaluations.`);
    }
    if (b.computed_on && b.computed_on !== "model") lines.push(` Computed on the ${b.computed_on}; see its verification on the model below.`);
    return el("div", { class: "statement " + (ok ? "good" : "bad") }, ...lines);
  }
  // The optimiser worked on requirements tightened by the reserve; the verification checks the requirements themselves.
  function reserveNote(reserve) {
    return reserve > 0 ? ` Computed with a margin reserve of ${reserve} (each requirement tightened by ${num(100 * reserve, 3)} % of its scale), ` +
      "so its purity and worst case are against the tightened requirements; the verification checks the requirements themselves." : "";
  }
  function verificationStatement(v, title) {
    const ok = !v.violates;
    const parts = [el("b", {}, title + ": ")];
    if (v.samples !== undefined) parts.push(`${v.good} of ${v.samples} fresh samples good (${pct(v.good / Math.max(1, v.samples), 2)}); one-sided lower bound ${num(v.lower_bound, 4)} at ${pct(v.confidence, 0)} confidence. `);
    if (v.worst_case) {
      const w = v.worst_case;
      const m = Object.entries(w.margins || {}).map(([k, x]) => `${k}: ${num(x, 3)}`).join(", ");
      parts.push(w.violates ? `Worst case VIOLATES the requirements (margins ${m}).` : `Worst case found: margins ${m} — no violation.`);
    }
    if (v.failures && v.failures.length)
      parts.push(" Failing samples per requirement: " + v.failures.map(f => `${f.requirement} (${f.condition}): ${f.count}`).join(", ") + ".");
    if (v.failed) parts.push(` ${v.failed} evaluations failed (first: ${v.first_error}).`);
    return el("div", { class: "statement " + (ok ? "good" : "bad") }, ...parts);
  }

  // ---------- solution-compensation spaces (a late variable) ----------
  for (const cs of stepsOf("compensation").filter(s => s.files["box.json"])) {
    const b = cs.files["box.json"], late = b.late, s = cs.summary;
    const range = late.range.map(x => num(x, 4)).join(", ");
    const rule = late.centre_intervals.length ? late.centre_intervals.map(i => `[${num(i[0], 5)}, ${num(i[1], 5)}]`).join(" and ") : "none found";
    const lines = [el("b", {}, `Late variable ${late.variable}: `),
      `chosen per early design by a search over [${range}] ${late.unit || ""} (${late.grid} grid values, resolution ${late.tolerance} of the range): ` +
      `an early design is good when some ${late.variable} makes it good. ${late.early_designs.toLocaleString("en")} early designs cost ` +
      `${late.model_evaluations.toLocaleString("en")} model evaluations. At the box centre the admissible ${late.variable}: ${rule}.`];
    if (s.plain) lines.push(` The box of step '${s.plain.step}' (volume fraction ${num(s.plain.volume_fraction, 3)}, ${late.variable} ` +
      `${pct(s.plain.late_width_share)} of its range) projected onto the early variables: ${num(s.plain.projected_volume_fraction, 3)}; ` +
      `the compensation space is ${s.plain.ratio === null ? "–" : num(s.plain.ratio, 3)} times that.`);
    const content = [el("div", { class: "statement" }, ...lines), boxStatement(b, `Early box (step '${cs.name}')`),
      table(["variable", "lower", "upper", "unit"], Object.entries(b.variables).map(([k, r]) => [k, num(r.lower, 5), num(r.upper, 5), r.unit || ""]), [1, 2])];
    if (cs.files["verify.json"])
      content.push(verificationStatement(cs.files["verify.json"], "Verification on the model (each sampled early design searched for a good late value)"));
    main.appendChild(section("compensation-" + cs.name, `Compensation space: ${late.variable} decided late`, ...content));
  }

  // ---------- given boxes verified on the model ----------
  const vb = lastStep("verify-boxes");
  if (vb && vb.files["boxes.json"]) {
    main.appendChild(section("given-boxes", "Given boxes, verified on the model",
      ...vb.files["boxes.json"].map(b => verificationStatement(b, `Box '${b.name}'`))));
  }

  // ---------- sweeps (Figure 12 style) ----------
  const sweeps = stepsOf("sweep");
  if (sweeps.length) {
    const content = [];
    for (const s of sweeps) {
      const f = s.files["sweep.csv"];
      if (!f) continue;
      const cols = f.columns;
      const variable = s.summary.variable;
      const grid = el("div", { class: "grid" });
      for (const q of s.summary.qois) {
        const traces = s.summary.designs.map((d, k) => {
          const idx = cols.design.map((x, i) => x === d ? i : -1).filter(i => i >= 0);
          return { type: "scatter", mode: "lines+markers", name: d, x: idx.map(i => cols[variable][i]), y: idx.map(i => cols[q][i]),
                   line: { color: palette[k % palette.length] }, marker: { size: 5 },
                   hovertemplate: `${d}<br>${variable} = %{x}<br>${q} = %{y:.4g}<extra></extra>` };
        });
        const limits = problem.requirements.filter(r => r.qoi === q);
        const shapes = [];
        for (const r of limits) for (const lim of [r.min, r.max]) if (lim !== null && lim !== undefined)
          shapes.push({ type: "line", xref: "paper", x0: 0, x1: 1, y0: lim, y1: lim, line: { color: "#c0392b", dash: "dash", width: 1.5 } });
        grid.appendChild(plot(`sweep-${s.name}-${q}`, traces, {
          title: { text: `${q} over ${variable}`, font: { size: 14 } }, xaxis: { title: { text: label(variable) } },
          yaxis: { title: { text: label(q) } }, shapes }));
      }
      content.push(el("h3", {}, `Sweep '${s.name}': ${variable} at ${s.summary.designs.join(", ")}`), grid);
    }
    main.appendChild(section("sweeps", "Sensitivity sweeps", ...content));
  }

  // ---------- spread: the QoIs over plausible ranges of unknown parameters ----------
  const spreads = stepsOf("spread");
  if (spreads.length) {
    const content = [];
    for (const s of spreads) {
      const j = s.files["spread.json"];
      if (!j) continue;
      const headers = ["design", "parameter", "range"];
      for (const q of j.qois) headers.push(`${label(q)}: nominal`, "min … max", "spread");
      const rows = [];
      const rel = (lo, hi, nom) => (nom && Number.isFinite(lo) && Number.isFinite(hi)) ? `${pct((lo - nom) / Math.abs(nom))} … ${pct((hi - nom) / Math.abs(nom))}` : "–";
      for (const r of [...j.ranges, ...j.envelope].sort((a, b) => j.designs.indexOf(a.design) - j.designs.indexOf(b.design))) {
        const row = [r.design, r.parameter || el("b", {}, "all (one at a time)"), r.range ? `${num(r.range[0])} … ${num(r.range[1])}` : ""];
        for (const q of j.qois) row.push(num(r.nominal[q]), `${num(r.min[q])} … ${num(r.max[q])}`, rel(r.min[q], r.max[q], r.nominal[q]));
        rows.push(row);
      }
      const numeric = [];
      for (let i = 0; i < j.qois.length; ++i) numeric.push(3 + 3 * i);
      content.push(el("h3", {}, `Spread '${s.name}': ${j.parameters.map(p => p.name).join(", ")}`),
        el("p", { class: "note" }, `Each parameter over its range (${j.points} values), one at a time, the others nominal.` +
          (s.summary.failed ? ` ${s.summary.failed} runs failed (see spread.csv).` : "")),
        table(headers, rows, numeric));
    }
    main.appendChild(section("spread", "Model uncertainty", ...content));
  }

  // ---------- time series (Figure 9 style) ----------
  if (data.time_series && data.time_series.length) {
    const content = [];
    for (const ts of data.time_series) {
      const t = ts.columns[ts.names[0]];
      let i0 = 0, i1 = t.length;
      const inWindow = ts.columns.in_window;
      if (!ts.window && inWindow && inWindow.some(v => v > 0)) {
        // the steady-state cycles the QoIs were computed from (the model marks them)
        i0 = inWindow.findIndex(v => v > 0);
        i1 = inWindow.length - [...inWindow].reverse().findIndex(v => v > 0);
      } else if (ts.window) {
        i0 = t.findIndex(x => x >= ts.window[0]);
        i1 = t.findIndex(x => x > ts.window[1]);
        if (i0 < 0) i0 = 0;
        if (i1 < 0) i1 = t.length;
      }
      const tt = t.slice(i0, i1);
      const accel = ts.names.filter((n, k) => k > 0 && /(^|_)a/.test(n) && (ts.units[k] || "").includes("s^2"));
      const grid = el("div", { class: "grid" });
      for (const axis of ["x", "z", "y"]) {
        const names = accel.filter(n => new RegExp(`(^|_)a_?(w_?)?${axis}|a${axis}`).test(n));
        if (!names.length) continue;
        const traces = names.map(n => ({ type: "scatter", mode: "lines", name: n, x: tt, y: ts.columns[n].slice(i0, i1),
                                          line: { width: /w/.test(n.replace(/^a/, "")) ? 2 : 1.2 } }));
        // Columns name their point after '@' (mbs models: "a_x@top.handle[body]").
        const points = [...new Set(names.map(n => n.includes("@") ? n.slice(n.indexOf("@") + 1) : "").filter(p => p))];
        const where = points.length ? points.join(", ") : "holding point";
        grid.appendChild(plot(`timeseries-${ts.design}-${axis}`, traces, {
          title: { text: `${ts.design}: acceleration at ${where}, ${axis}`, font: { size: 14 } },
          xaxis: { title: { text: "time [s]" } }, yaxis: { title: { text: "acceleration [m/s²]" } } }, "wide"));
      }
      content.push(el("h3", {}, `Design '${ts.design}'`), ts.note ? el("p", { class: "note" }, ts.note) : null, grid,
        el("p", { class: "note" }, `Shown: t = ${num(tt[0], 4)} … ${num(tt[tt.length - 1], 4)} s` +
          `${ts.window ? " (time_window)" : inWindow ? " (the window the QoIs use)" : ""}; the whole run is in report-files/timeseries-${ts.design}.csv.`));
    }
    main.appendChild(section("time-series", "Time series", ...content));
  }

  // ---------- component design (steps 3 and 4: cascade, optimisation, DoE, assembly) ----------
  {
    const content = [];
    const fmtRange = (lo, hi) => `${num(lo, 4)} … ${num(hi, 4)}`;
    for (const c of stepsOf("cascade")) {
      for (const comp of c.summary.components || []) {
        content.push(el("h3", {}, `Requirements of '${comp.component}' (from the system box)`));
        content.push(table(["component QoI", "unit", "lower", "upper", "from system variable"],
          comp.requirements.map(r => [r.qoi, r.unit, num(r.lower, 5), num(r.upper, 5),
                                      r.from_variable + (r.factor !== 1 ? ` × ${num(r.factor)}` : "")]), [2, 3]));
      }
    }
    for (const o of stepsOf("component-optimize")) {
      const r = o.files["result.json"];
      if (!r) continue;
      content.push(el("h3", {}, `Optimisation '${o.name}': ${r.problem}`));
      content.push(el("div", { class: "statement " + (r.feasible ? "good" : "bad") },
        el("b", {}, r.feasible ? "A design meets every component requirement: " : "No design found that meets every requirement: "),
        `${r.algorithm}, objective ${r.objective}, ${r.evaluations} evaluations (${r.stop_reason}).`));
      const detail = Object.entries(r.design).map(([k, v]) => `${k} = ${num(v, 5)}`).join(", ");
      content.push(el("p", {}, "Design details: " + detail));
      content.push(table(["requirement", "value", "margin", "result"],
        r.requirements.map(q => [q.text, num(q.value, 5), num(q.margin, 3), mark(q.holds)]), [1, 2]));
      const h = o.files["history.csv"];
      if (h && h.rows > 1)
        content.push(plot(`optimize-${o.name}`, [
          { type: "scatter", mode: "lines+markers", name: "worst normalised margin", x: h.columns.evaluation, y: h.columns.worst_margin,
            marker: { size: 4, color: h.columns.feasible.map(f => f ? "#2e7d32" : "#c0392b") },
            hovertemplate: "evaluation %{x}<br>worst margin %{y:.4g}<extra></extra>" }], {
          title: { text: `${o.name}: convergence`, font: { size: 14 } }, xaxis: { title: { text: "evaluation" }, ...wholeTicks(h.columns.evaluation) },
          yaxis: { title: { text: "worst normalised margin (≥ 0: feasible)" } },
          shapes: [{ type: "line", xref: "paper", x0: 0, x1: 1, y0: 0, y1: 0, line: { color: "#c0392b", dash: "dash", width: 1 } }] }));
    }
    for (const d of stepsOf("component-doe")) {
      const a = d.files["admissible.json"];
      if (!a) continue;
      const cvars = a.problem.variables.map(v => v.name), cqois = a.problem.qois.map(q => q.name);
      content.push(el("h3", {}, `Design of experiments '${d.name}': ${a.problem.name}`));
      content.push(el("p", {}, `${a.good} of ${a.samples} designs (${a.method}) meet every component requirement; ${a.failed} evaluations failed. ` +
        "All admissible designs, best margin first:"));
      content.push(table(["sample", ...cvars, ...cqois, "worst margin"],
        a.admissible.map(x => [x.sample, ...cvars.map(v => num(x.design[v], 4)), ...cqois.map(q => num(x.qoi[q], 4)), num(x.worst_margin, 3)]),
        [...Array(cvars.length + cqois.length + 2).keys()].slice(1)));
    }
    const asm = lastStep("assemble");
    if (asm && asm.files["design.json"]) {
      const j = asm.files["design.json"];
      content.push(el("h3", {}, `The assembled system design '${j.name}'`));
      content.push(table(["variable", "value", "unit", "from"],
        vars.map(v => [v.name, num(j.values[v.name], 5), v.unit, j.sources[v.name] || `the ${j.base}`]), [1]));
    }
    if (content.length) main.appendChild(section("components", "Component design", ...content));
  }

  // ---------- validation (Table 13 style) ----------
  const val = lastStep("validate");
  if (val && val.files["validation.json"]) {
    const list = val.files["validation.json"];
    const rows = [];
    for (const r of problem.requirements) {
      const limit = [r.min !== null ? `≥ ${num(r.min)}` : null, r.max !== null ? `≤ ${num(r.max)}` : null].filter(Boolean).join(", ");
      const row = [r.id, r.qoi, unitOf(r.qoi), limit];
      for (const d of list) {
        const v = d.qoi[r.qoi];
        const m = d.margins[r.id];
        row.push(d.status === "failed" ? el("span", { class: "fail" }, "failed") :
          el("span", {}, num(v, 4) + " ", mark(m !== null && m >= 0)));
      }
      rows.push(row);
    }
    rows.push(["all", "", "", "", ...list.map(d => d.status === "failed" ? el("span", { class: "fail" }, "failed: " + d.error) : mark(d.good))]);
    main.appendChild(section("validation", "System validation",
      table(["requirement", "QoI", "unit", "limit", ...list.map(d => d.name)], rows),
      el("h3", {}, "Validated designs"), designTable(list)));
  }

  // ---------- run facts ----------
  main.appendChild(section("run", "Run facts",
    table(["step", "kind", "status", "system-model evaluations", "other models (component, surrogate)", "wall time [s]"],
      run.steps.map(s => [s.name, s.kind, s.status, (s.evaluations || 0).toLocaleString("en"),
                          s.other_evaluations ? s.other_evaluations.toLocaleString("en") : "", num(s.wall_s || 0, 3)]), [3, 4, 5]),
    el("p", { class: "note" }, `solspace ${run.solspace_version}; problem file ${run.problem_file} (hash ${run.problem_hash}); ` +
      `seed ${run.seed}; ${run.threads} threads; started ${run.started}${run.finished ? ", finished " + run.finished : ""}. ` +
      `Charts: SVG${webgl ? ", WebGL above " + svgPointLimit.toLocaleString("en") + " points" : ""}; use the camera icons to save PNG or SVG.`)));

  // ---------- table of contents and drawing ----------
  for (const [id, title] of sections) nav.appendChild(el("a", { href: "#" + id }, title));
  for (const [div, traces, layout] of plots) Plotly.newPlot(div, traces, layout, plotConfig);
  document.body.setAttribute("data-plots", String(plots.length));
  document.body.setAttribute("data-ready", "1");
})();
