// Checks the web version in headless Chromium (run by .ci/web):
//   node .ci/web-check.mjs BASE_URL SCREENSHOT [LAB_SCREENSHOT]
// Reads the page's status line (<div id="ossa-status">, see README "Web version"), never pixels
// for state. Exits non-zero with the reason on the first failed check.
import { chromium } from 'playwright-core';

const [base, screenshotPath, labShotPath] = process.argv.slice(2);
const FIRST_FRAME_BUDGET_MS = 3000;
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

/** The status line as fields: { state, document, coordinates, edits, pose, ..., error }. */
function parseStatus(line) {
  const [head, error = '-'] = line.split('; error: ');
  const [state, ...rest] = head.split('; ');
  const fields = { state, error };
  for (const part of rest) {
    const at = part.indexOf(': ');
    fields[part.slice(0, at)] = part.slice(at + 2);
  }
  return fields;
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
const context = await browser.newContext({ viewport: { width: 1440, height: 900 }, acceptDownloads: true });

/** Opens `query`, waits for the status to leave "loading", returns [page, status, ms to ready]. */
async function open(query) {
  const page = await context.newPage();
  page.on('pageerror', (e) => console.log(`  page error: ${e.message}`));
  const started = Date.now();
  await page.goto(base + query);
  await page.waitForFunction(
    () => /^(ready|failed)/.test(document.getElementById('ossa-status')?.textContent ?? ''),
    null, { timeout: 120000 });
  const ms = Date.now() - started;
  await page.waitForTimeout(500);
  return [page, await status(page), ms];
}
const status = async (page) => parseStatus(await page.$eval('#ossa-status', (e) => e.textContent));

// 1. The humanoid: ready, 54 coordinates, first frame within budget.
const [page, s, readyMs] = await open('');
console.log(`  status: ${JSON.stringify(s)}`);
check(s.state === 'ready' && s.document === 'humanoid' && s.coordinates === '54' && s.error === '-'
  && s.lab === 'closed' && s.lesson === '-',
  'the humanoid opens: ready, 54 coordinates, lab closed, no lesson, no error');
const firstFrame = Number(s['first-frame-ms']);
check(firstFrame > 0 && firstFrame <= FIRST_FRAME_BUDGET_MS,
  `first frame ${firstFrame} ms after the page started (budget ${FIRST_FRAME_BUDGET_MS} ms; status ready after ${readyMs} ms)`);

// 2. A drag in the viewport: from the left hand's tip (the default layout at 1440×900), IK moves
// the arm; Ctrl+Z puts the pose back.
const before = await status(page);
await page.mouse.move(829, 226);
await page.mouse.down();
for (let i = 1; i <= 10; i++) {
  await page.mouse.move(829 - 4 * i, 226 - 10 * i);
  await page.waitForTimeout(60);
}
await page.mouse.up();
await page.waitForTimeout(800);
const dragged = await status(page);
check(dragged.pose !== before.pose && Number(dragged.edits) > Number(before.edits),
  `a drag on the canvas moves coordinates (pose ${before.pose} -> ${dragged.pose}, edits ${before.edits} -> ${dragged.edits})`);
await page.keyboard.press('Control+z');
await page.waitForTimeout(800);
const undone = await status(page);
check(undone.state === 'ready' && undone.pose === before.pose, `Ctrl+Z undoes the drag (pose ${undone.pose})`);

// 3. The screenshot is not blank: many colours, and the viewport is not one flat tone.
await page.screenshot({ path: screenshotPath });
const png = (await page.screenshot()).toString('base64');
const colours = await page.evaluate(async (data) => {
  const image = new Image();
  image.src = `data:image/png;base64,${data}`;
  await image.decode();
  const canvas = new OffscreenCanvas(image.width, image.height);
  const g = canvas.getContext('2d');
  g.drawImage(image, 0, 0);
  const px = g.getImageData(320, 60, 700, 480).data; // the viewport
  const seen = new Set();
  for (let i = 0; i < px.length; i += 4) seen.add((px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | px[i + 2] >> 3);
  return seen.size;
}, png);
check(colours > 200, `the screenshot is not blank (${colours} colours in the viewport; saved ${screenshotPath})`);

// 4. Save downloads a project file (the name is typed in the path field, as the browser has no
// save dialog), and the file opens again when dropped onto the page.
await page.keyboard.press('Control+Shift+S');
await page.waitForTimeout(800);
const downloading = page.waitForEvent('download', { timeout: 10000 }).catch(() => null);
await page.mouse.click(44, 122); // the Save button of the "Save as" window (top left)
const download = await downloading;
let saved = null;
if (download) {
  const chunks = [];
  for await (const chunk of await download.createReadStream()) chunks.push(chunk);
  try { saved = JSON.parse(Buffer.concat(chunks).toString('utf8')); } catch { saved = null; }
}
check(download?.suggestedFilename() === 'humanoid.ossa' && saved?.format === 'ossa',
  `Save as downloads a project (${download?.suggestedFilename()}, format ${saved?.format})`);
await page.close();

// 5. A file dropped onto the canvas opens (the page's own arm fixture as a dropped file).
const [dropPage] = await open('');
const dataTransfer = await dropPage.evaluateHandle(async () => {
  const bytes = await (await fetch('fixtures/arm.ossa')).arrayBuffer();
  const transfer = new DataTransfer();
  transfer.items.add(new File([bytes], 'dropped-arm.ossa'));
  return transfer;
});
await dropPage.dispatchEvent('#ossa-canvas', 'drop', { dataTransfer });
await dropPage.waitForTimeout(1500);
const dropped = await status(dropPage);
check(dropped.document === 'arm' && dropped.coordinates === '6', `a dropped file opens (${dropped.document}, ${dropped.coordinates} coordinates)`);
await dropPage.close();

// 6. The URL chooses what opens: the lab at the lesson's first step; Alt+→ (the lesson's "Next
// step" shortcut) moves to step 2, Alt+← back to step 1.
const [gimbal, g] = await open('?rig=gimbal&lesson=gimbal-lock');
const steps = /^gimbal-lock step 1 of (\d+)$/.exec(g.lesson)?.[1];
check(g.state === 'ready' && g.document === 'gimbal' && g.lab === 'open' && Number(steps) > 1 && g.error === '-',
  `?rig=gimbal&lesson=gimbal-lock opens the lab at the lesson's first step (lab: ${g.lab}, lesson: ${g.lesson})`);
if (labShotPath) await gimbal.screenshot({ path: labShotPath });
await gimbal.focus('#ossa-canvas');
await gimbal.keyboard.press('Alt+ArrowRight');
await gimbal.waitForTimeout(800);
const next = await status(gimbal);
check(next.lesson === `gimbal-lock step 2 of ${steps}` && next.lab === 'open',
  `Alt+→ moves the lesson to step 2 (lesson: ${next.lesson})`);
await gimbal.keyboard.press('Alt+ArrowLeft');
await gimbal.waitForTimeout(800);
const back = await status(gimbal);
check(back.lesson === `gimbal-lock step 1 of ${steps}`, `Alt+← goes back to step 1 (lesson: ${back.lesson})`);
await gimbal.close();
const [filePage, f] = await open('?file=fixtures/arm.ossa');
check(f.document === 'arm' && f.coordinates === '6' && f.error === '-', '?file= on the same server opens it');
await filePage.close();
const [foreign, x] = await open('?file=https://example.com/rig.glb');
check(x.document === 'humanoid' && x.error.includes('only files on this server'), `?file= elsewhere is refused (${x.error})`);
await foreign.close();
const [badRig, b] = await open('?rig=nope');
check(b.document === 'humanoid' && b.error.includes('no such built-in rig'), 'an unknown rig says so and opens the humanoid');
await badRig.close();

await browser.close();
if (failures.length > 0) {
  console.log(`${failures.length} web check(s) failed`);
  process.exit(1);
}
console.log(`web checks passed; first frame ${firstFrame} ms`);
