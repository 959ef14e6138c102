// End-to-end test of the review report in headless Chromium, and JSON Schema validation (ajv) of
// every file pbd emits. Run by ctest (tests/CMakeLists.txt):
//   node report.test.mjs <pbd executable> <scratch folder> <repository root>
// It synthesizes a 3-task recording, analyses it, reviews it, opens the report from file:// with
// the network blocked, checks that it loads with no console errors and every image is present,
// moves a breakpoint and picks a label in the page's editor, exports the overrides, applies them
// with `pbd override --from`, checks the session changed as asked, then accepts and emits, and
// validates the session, the overrides, the commands and the bundled recordings against
// docs/schemas/.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import Ajv2020 from 'ajv/dist/2020.js';
import { chromium } from 'playwright-core';

const [pbd, scratch, root] = process.argv.slice(2);
if (!pbd || !scratch || !root) {
  console.error('usage: node report.test.mjs <pbd> <scratch> <repo root>');
  process.exit(2);
}
let failures = 0;
function check(ok, what) {
  if (ok) {
    console.log(`ok   ${what}`);
  } else {
    console.log(`FAIL ${what}`);
    failures++;
  }
}
// Under the sanitizer build, leak checking stays with the gtest suites: this test is about the page,
// and LeakSanitizer's exit-time tracer in clang 14 crashes intermittently in GL processes.
const asanOptions = [process.env.ASAN_OPTIONS, 'detect_leaks=0'].filter(Boolean).join(':');
function run(...args) {
  return execFileSync(pbd, args, {
    cwd: scratch, encoding: 'utf8',
    env: { ...process.env, SOURCE_DATE_EPOCH: '1765530000', ASAN_OPTIONS: asanOptions },
  });
}

fs.rmSync(scratch, { recursive: true, force: true });
fs.mkdirSync(scratch, { recursive: true });

// --- JSON Schemas --------------------------------------------------------------------------
const ajv = new Ajv2020({ allErrors: true, strict: true });
const schemas = {};
for (const name of ['recording', 'session', 'overrides', 'commands', 'robot-plan', 'robot', 'rig']) {
  schemas[name] = ajv.compile(JSON.parse(fs.readFileSync(path.join(root, 'docs', 'schemas', `${name}.schema.json`), 'utf8')));
}
function validate(kind, file) {
  const doc = JSON.parse(fs.readFileSync(file, 'utf8'));
  const ok = schemas[kind](doc);
  check(ok, `${path.basename(file)} matches ${kind}.schema.json` + (ok ? '' : `: ${ajv.errorsText(schemas[kind].errors)}`));
  return doc;
}

// --- Pipeline ------------------------------------------------------------------------------
run('synth', 'task.json', '-n', '3', '--seed', '4');
validate('recording', path.join(scratch, 'task.json'));
for (const f of fs.readdirSync(path.join(root, 'assets', 'recordings'))) {
  if (f.endsWith('.json') && !f.endsWith('.truth.json')) validate('recording', path.join(root, 'assets', 'recordings', f));
}
run('analyze', 'task.json', '-o', 'task.session.json');
const session0 = validate('session', path.join(scratch, 'task.session.json'));
run('review', 'task.session.json', '-o', 'report');

// --- The report in Chromium ----------------------------------------------------------------
const profile = fs.mkdtempSync(path.join(scratch, 'chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.PBD_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  acceptDownloads: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
const page = await context.newPage();
const consoleErrors = [];
const external = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));
await page.route('**/*', (route) => {
  const url = route.request().url();
  if (url.startsWith('file:') || url.startsWith('blob:') || url.startsWith('data:')) return route.continue();
  external.push(url);
  return route.abort();
});
await page.goto(pathToFileURL(path.join(scratch, 'report', 'index.html')).href, { waitUntil: 'load' });
// Lazy images: scroll everything into view, then wait until each has loaded.
await page.evaluate(async () => {
  for (const img of document.images) img.loading = 'eager';
  await Promise.all([...document.images].map((img) => img.decode().catch(() => null)));
});
const images = await page.evaluate(() => [...document.images].map((img) => ({ src: img.getAttribute('src'), w: img.naturalWidth })));
check(images.length >= 3 + 3 * 5, `report has ${images.length} images (profiles, table, diagram, 5 per subtask)`);
for (const im of images) check(im.w > 0, `image ${im.src} loaded`);
check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);
check(external.length === 0, `no network requests${external.length ? ': ' + external.join(', ') : ''}`);
// The replay video plays in the browser (VP8 WebM): metadata loads with the right size and a
// duration of the recording's length.
const video = await page.evaluate(async () => {
  const v = document.getElementById('replay-video');
  if (!v) return null;
  if (v.readyState < 1) await new Promise((ok) => { v.addEventListener('loadedmetadata', ok, { once: true }); v.addEventListener('error', ok, { once: true }); v.load(); });
  return { w: v.videoWidth, h: v.videoHeight, d: v.duration, error: v.error ? v.error.code : 0 };
});
check(video !== null && video.error === 0 && video.w === 640 && video.h === 360,
      `replay video plays: ${JSON.stringify(video)}`);
const recordedSeconds = session0.recording.duration_s;
check(video !== null && Math.abs(video.d - recordedSeconds) < 0.5, `replay lasts the recording's ${recordedSeconds.toFixed(1)} s`);
const status = await page.textContent('#status');
check(status.includes('awaiting review'), `status says awaiting review (${status})`);

// --- The editor ---------------------------------------------------------------------------
const g2 = session0.results.subtasks[1].grasp_frame;
await page.fill('#grasp-2', String(g2 + 1));
await page.selectOption('#label-3', 'tripod');
// An invalid edit disables the export and says why.
await page.fill('#ungrasp-1', '0');
check(await page.isDisabled('#export-overrides'), 'export disabled for a frame outside the recording');
check((await page.textContent('#editor-error')).includes('outside'), 'the editor says why');
await page.fill('#ungrasp-1', String(session0.results.subtasks[0].ungrasp_frame));
check(!(await page.isDisabled('#export-overrides')), 'export enabled again');
const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-overrides')]);
const exported = path.join(scratch, 'overrides.json');
await download.saveAs(exported);
const textarea = await page.inputValue('#overrides-output');
check(textarea === fs.readFileSync(exported, 'utf8'), 'downloaded overrides equal the shown text');

const overrides = validate('overrides', exported);
check(overrides.base_digest === session0.results.digest, 'the export is bound to the reviewed results');
run('override', 'task.session.json', '--from', 'overrides.json');
const session1 = validate('session', path.join(scratch, 'task.session.json'));
check(session1.results.subtasks[1].grasp_frame === g2 + 1, `subtask 2 grasp moved to ${g2 + 1}`);
check(session1.results.subtasks[2].label.type === 'tripod' && session1.results.subtasks[2].label.overridden,
      'subtask 3 labelled tripod by the operator');
check(session1.results.subtasks[0].grasp_frame === session0.results.subtasks[0].grasp_frame, 'subtask 1 unchanged');
// The same export again is refused: it was made against the results before the override.
let refused = false;
try { run('override', 'task.session.json', '--from', 'overrides.json'); } catch (e) { refused = e.status === 1; }
check(refused, 'a stale export is refused');

// --- Accept and emit ----------------------------------------------------------------------
let emitRefused = false;
try { run('emit', 'task.session.json', '-o', 'commands.json'); } catch (e) { emitRefused = e.status === 1; }
check(emitRefused && !fs.existsSync(path.join(scratch, 'commands.json')), 'emit refused before acceptance');
run('review', 'task.session.json', '-o', 'report');
run('accept', 'task.session.json', '--by', 'browser-test');
run('emit', 'task.session.json', '-o', 'commands.json');
const commands = validate('commands', path.join(scratch, 'commands.json'));
check(commands.commands.filter((c) => c.op === 'grasp').length === 3, 'three grasp commands');
validate('session', path.join(scratch, 'task.session.json'));

// --- The translator's plan and the robot files ------------------------------------------------
// `pbd plan` exits 4 for an infeasible plan and still writes plan.json.
let planStatus = 0;
try { run('plan', 'task.session.json', '-o', 'plan', '--no-images'); } catch (e) { planStatus = e.status; }
check(planStatus === 0 || planStatus === 4, `pbd plan ran (exit ${planStatus})`);
const plan = validate('robot-plan', path.join(scratch, 'plan', 'plan.json'));
check(plan.robot.accepted === null && (plan.robot.feasible || plan.robot.reason.length > 0),
  'the plan is unaccepted and says why when infeasible');
const robotFiles = [];
(function walk(dir) {
  for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) walk(p);
    else if (e.name.endsWith('.robot.json')) robotFiles.push(p);
  }
})(path.join(root, 'assets', 'robots'));
check(robotFiles.length >= 11, `${robotFiles.length} robot files`);
for (const f of robotFiles) validate('robot', f);
// A rig file as `pbd calibrate` writes it (the rig fuzzer's seed, made by tests/app/stereo_cli_test.cc).
validate('rig', path.join(root, 'tests', 'fuzz', 'corpus', 'rig_json_fuzz', 'rig.json'));
// A session with a range analysis (Version 1: before/after images of a 1-task): its schema covers it.
run('synth', 'ranged.json', '-n', '1', '--range-images', 'version1');
validate('recording', path.join(scratch, 'ranged.json'));
run('analyze', 'ranged.json', '-o', 'ranged.session.json', '--no-adjust');
const ranged = validate('session', path.join(scratch, 'ranged.session.json'));
check(ranged.results.subtasks[0].range_analysis !== null && ranged.results.subtasks[0].range_analysis.version === 1 &&
  ranged.results.subtasks[0].range_analysis.poses.length === 2, 'the range analysis is in the session');

// A feasible plan end to end: the bundled pick-and-place onto the PUMA 560 with the Utah/MIT hand,
// the mapping and the plan kept in the session (its schema covers them), the accepted plan emitted.
fs.copyFileSync(path.join(root, 'assets', 'recordings', 'pick_and_place_cylinder.json'), path.join(scratch, 'pick.json'));
run('analyze', 'pick.json', '-o', 'pick.session.json', '--robot', 'utah_mit_hand');
const robotSession = validate('session', path.join(scratch, 'pick.session.json'));
check(robotSession.robots.length === 1 && robotSession.results.robots.length === 1 &&
      robotSession.results.robots[0].plan.feasible, 'the session keeps the robot and its feasible plan');
run('accept', 'pick.session.json', '--by', 'browser-test');
run('emit', 'pick.session.json', '-o', 'pick.commands.json', '--hand', 'utah_mit_hand');
const robotCommands = validate('commands', path.join(scratch, 'pick.commands.json'));
check(robotCommands.robot !== null && robotCommands.robot.feasible && robotCommands.robot.trajectory.length > 100,
  `robot block with ${robotCommands.robot ? robotCommands.robot.trajectory.length : 0} trajectory points`);
const csvLines = fs.readFileSync(path.join(scratch, 'pick.commands.csv'), 'utf8').trim().split('\n');
check(csvLines.length === robotCommands.robot.trajectory.length + 1, 'the CSV has one row per trajectory point');
check(robotCommands.robot.trajectory.length === robotSession.results.robots[0].plan.trajectory.length,
      'the emitted trajectory is the one the session kept (the accepted plan)');

// The report with a robot (Kang Fig. 90): its section, the execution snapshots and the video.
run('review', 'pick.session.json', '-o', 'pick-report');
consoleErrors.length = 0;
await page.goto(pathToFileURL(path.join(scratch, 'pick-report', 'index.html')).href, { waitUntil: 'load' });
await page.evaluate(async () => {
  for (const img of document.images) img.loading = 'eager';
  await Promise.all([...document.images].map((img) => img.decode().catch(() => null)));
});
const robotImages = await page.evaluate(() => [...document.images].map((img) => ({ src: img.getAttribute('src'), w: img.naturalWidth })));
check(robotImages.some((im) => im.src === 'robot_utah_mit_hand/execution.png' && im.w === 960), 'execution snapshots shown');
for (const im of robotImages) check(im.w > 0, `image ${im.src} loaded`);
const execution = await page.evaluate(async () => {
  const v = document.querySelector('#robot-utah_mit_hand video');
  if (!v) return null;
  if (v.readyState < 1) await new Promise((ok) => { v.addEventListener('loadedmetadata', ok, { once: true }); v.addEventListener('error', ok, { once: true }); v.load(); });
  return { w: v.videoWidth, h: v.videoHeight, d: v.duration, error: v.error ? v.error.code : 0 };
});
const robotPlan = JSON.parse(fs.readFileSync(path.join(scratch, 'pick-report', 'robot_utah_mit_hand', 'plan.json'), 'utf8'));
check(execution !== null && execution.error === 0 && execution.w === 640 && Math.abs(execution.d - robotPlan.robot.duration_s) < 0.5,
      `execution video plays for the plan's ${robotPlan.robot.duration_s.toFixed(1)} s: ${JSON.stringify(execution)}`);
check(consoleErrors.length === 0, `no console errors in the robot report${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);
await context.close();
fs.rmSync(profile, { recursive: true, force: true });

console.log(failures === 0 ? 'all browser checks passed' : `${failures} browser check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
