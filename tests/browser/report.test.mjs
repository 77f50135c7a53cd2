// Browser test of report.html: opens the page in headless Chromium (Debian's
// chromium, driven by playwright-core), and checks what a user sees:
//   - no console errors;
//   - every projection plot shows exactly the sampled designs (counted from
//     the step's samples.csv, independently of the page's data) and one
//     rectangle per box;
//   - hovering over a point shows that design's values;
//   - a screenshot is saved as a test artefact.
// Usage: node report.test.mjs OUTDIR SCREENSHOT.png
import { readFileSync, readdirSync, existsSync, mkdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = await import(join(here, "../../web/node_modules/playwright-core/index.mjs"));

const [outdir, screenshot] = process.argv.slice(2);
let failures = 0;
function check(cond, what) {
  if (cond) console.log("ok   " + what);
  else { console.log("FAIL " + what); failures++; }
}

// Independent truth from the run's files.
const run = JSON.parse(readFileSync(join(outdir, "run.json"), "utf8"));
const sampleStep = run.steps.filter(s => s.kind === "sample").pop();
const csv = readFileSync(join(outdir, sampleStep.folder, "samples.csv"), "utf8").trim().split("\n");
const header = csv[0].split(",");
const samples = csv.length - 1;
const boxStep = run.steps.filter(s => s.kind === "box").pop();
const givenBoxes = (readFileSync(run.problem_file, "utf8").match(/^\[box\.[^\]]+\]/gm) || []).length;
const expectedBoxes = givenBoxes + (boxStep ? 1 : 0);

const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const browser = await chromium.launch({
  executablePath,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-unsafe-swiftshader"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("console", m => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", e => errors.push(String(e)));
  const requests = [];
  page.on("request", r => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:") && !r.url().startsWith("blob:")) requests.push(r.url()); });
  await page.goto("file://" + resolve(outdir, "report.html"));
  await page.waitForSelector("body[data-ready='1']", { timeout: 60000 });
  await page.waitForTimeout(500);
  check(errors.length === 0, `no console errors (${errors.join(" | ")})`);
  check(requests.length === 0, `no network requests (${requests.join(", ")})`);

  const plots = await page.evaluate(() => [...document.querySelectorAll(".plot")].map(gd => ({
    id: gd.id,
    traces: (gd.data || []).map(t => ({ name: t.name, type: t.type, n: (t.x || []).length })),
    shapes: ((gd.layout || {}).shapes || []).filter(s => s.type === "rect").length,
    rendered: !!gd._fullLayout,
    // what is drawn, not what was passed: SVG markers in the plot
    drawn: gd.querySelectorAll(".scatterlayer .trace path.point").length,
    named: (gd.data || []).filter(t => t.name === "named designs").reduce((a, t) => a + (t.x || []).filter(v => v !== undefined).length, 0),
  })));
  check(plots.length > 0 && plots.every(p => p.rendered), `all ${plots.length} plots rendered`);
  const projections = plots.filter(p => p.id.startsWith("projection-"));
  check(projections.length > 0, `${projections.length} projection plots`);
  for (const p of projections) {
    const points = p.traces.filter(t => t.name !== "named designs").reduce((a, t) => a + t.n, 0);
    check(points === samples, `${p.id}: ${points} sample points, expected ${samples}`);
    check(p.shapes === expectedBoxes, `${p.id}: ${p.shapes} boxes, expected ${expectedBoxes}`);
    check(p.drawn === samples + p.named, `${p.id}: ${p.drawn} markers drawn, expected ${samples} samples + ${p.named} named designs`);
  }
  const sweeps = plots.filter(p => p.id.startsWith("sweep-"));
  for (const s of run.steps.filter(s => s.kind === "sweep")) {
    const rows = readFileSync(join(outdir, s.folder, "sweep.csv"), "utf8").trim().split("\n").length - 1;
    const mine = sweeps.filter(p => p.id.startsWith(`sweep-${s.name}-`));
    check(mine.length === s.summary.qois.length, `sweep ${s.name}: one plot per QoI`);
    for (const p of mine) check(p.traces.reduce((a, t) => a + t.n, 0) === rows, `${p.id}: ${rows} points`);
  }

  // The box statement gives the evaluations of each phase, as the box file counts them.
  const boxJson = JSON.parse(readFileSync(join(outdir, boxStep.folder, "box.json"), "utf8"));
  const statementText = await page.evaluate(() => [...document.querySelectorAll("#box .statement")].map(e => e.textContent).join(" "));
  const statementEvals = boxJson.phases.statement.evaluations.toLocaleString("en");
  check(statementText.includes("per phase:") && statementText.includes(`fresh statement sample ${statementEvals}`),
        `the box statement gives the evaluations per phase (statement ${statementEvals}): "${statementText.slice(0, 240)}"`);

  // Hover over the first good design of the first projection and read its values.
  const target = await page.evaluate(() => {
    const gd = document.querySelector(".plot[id^='projection-']");
    const t = gd.data.findIndex(tr => tr.name !== "named designs" && tr.x.length > 0);
    const tr = gd.data[t];
    const fl = gd._fullLayout;
    const r = gd.getBoundingClientRect();
    const x = r.left + fl._size.l + fl.xaxis.l2p(tr.x[0]);
    const y = r.top + fl._size.t + fl.yaxis.l2p(tr.y[0]);
    return { id: gd.id, x, y, text: tr.text[0], top: window.scrollY };
  });
  await page.evaluate(id => document.getElementById(id).scrollIntoView({ block: "center" }), target.id);
  const pos = await page.evaluate(id => {
    const gd = document.getElementById(id);
    const t = gd.data.findIndex(tr => tr.name !== "named designs" && tr.x.length > 0);
    const tr = gd.data[t];
    const fl = gd._fullLayout;
    const r = gd.getBoundingClientRect();
    return { x: r.left + fl._size.l + fl.xaxis.l2p(tr.x[0]), y: r.top + fl._size.t + fl.yaxis.l2p(tr.y[0]) };
  }, target.id);
  await page.mouse.move(pos.x + 1, pos.y + 1);
  await page.mouse.move(pos.x, pos.y);
  await page.waitForTimeout(400);
  const hover = await page.evaluate(() => [...document.querySelectorAll(".hoverlayer .hovertext")].map(e => e.textContent).join(" "));
  const firstVar = header[1];
  check(hover.includes(firstVar + " ="), `hover label shows the design's values: "${hover.slice(0, 160)}"`);
  const wanted = target.text.replace(/<br>/g, " ").replace(/<[^>]+>/g, "");
  const firstLine = wanted.split(" ").slice(0, 3).join(" ");
  check(hover.includes(firstLine.replace(/<[^>]+>/g, "")), `hover shows the point under the mouse (${firstLine})`);

  if (screenshot) {
    mkdirSync(dirname(screenshot), { recursive: true });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: screenshot, fullPage: true });
    console.log("screenshot: " + screenshot);
  }
} finally {
  await browser.close();
}
if (failures) { console.log(`${failures} check(s) failed`); process.exit(1); }
console.log("all checks passed");
