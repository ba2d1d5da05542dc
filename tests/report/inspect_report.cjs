// Opens a graspd report in headless Chromium (playwright-core, the system's /usr/bin/chromium)
// and prints, as JSON, what the page drew: console errors, requests it tried to make, the heat
// map and trial table counts, and for every trial with a scene what three.js has in its scene
// graph plus how many canvas pixels differ from the background.
//   node inspect_report.cjs REPORT.html CHROMIUM  (NODE_PATH: the build's node_modules)
const path = require('node:path');
const fs = require('node:fs');
const os = require('node:os');
const { chromium } = require('playwright-core');

async function main() {
  const [report, executable] = process.argv.slice(2);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'graspd-report-test-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: executable,
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--no-first-run',
      '--disable-sync', '--disable-quic'],
  });
  const out = { consoleErrors: [], pageErrors: [], requests: [], trials: {} };
  try {
    const page = context.pages()[0] || await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') out.consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => out.pageErrors.push(String(e)));
    // The report must need nothing but itself: every request other than the file is refused
    // and recorded.
    const url = 'file://' + path.resolve(report);
    await page.route('**/*', (route) => {
      const requested = route.request().url();
      if (requested === url) return route.continue();
      out.requests.push(requested);
      return route.abort();
    });
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    out.report = await page.evaluate(() => ({
      heatCells: window.graspdReport.heatCells(),
      filledHeatCells: window.graspdReport.filledHeatCells(),
      trialRows: window.graspdReport.trialRows(),
      viewLinks: window.graspdReport.viewLinks(),
      charts: document.querySelectorAll('svg.chart').length,
      histogramBars: document.querySelectorAll('svg.histogram rect.bar').length,
      residualDots: document.querySelectorAll('svg.strip circle.dot').length,
      heatRates: [...document.querySelectorAll('svg.heatmap rect.heat-cell:not(.empty)')]
        .map((r) => ({ object: r.dataset.object, style: r.dataset.style, rate: Number(r.dataset.rate) })),
    }));
    const ids = await page.evaluate(() => [...document.querySelectorAll('a.view-link')]
      .map((a) => a.getAttribute('href').replace('#trial=', '')));
    for (const id of ids) {
      await page.click(`a.view-link[href="#trial=${id}"]`);
      await page.waitForFunction(() => !window.graspdViewer.renderPending);
      out.trials[id] = await page.evaluate(() => {
        const stats = window.graspdViewer.stats();
        // Pixels that are not the background: the drawing itself, read back from WebGL.
        const canvas = document.querySelector('.viewer-canvas canvas');
        const copy = document.createElement('canvas');
        copy.width = canvas.width;
        copy.height = canvas.height;
        const ctx = copy.getContext('2d');
        ctx.drawImage(canvas, 0, 0);
        const pixels = ctx.getImageData(0, 0, copy.width, copy.height).data;
        // The object is orange (r > g > b), the hand grey and darker than the background grid.
        let objectPixels = 0;
        let darkPixels = 0;
        for (let i = 0; i < pixels.length; i += 4) {
          const [r, g, b] = [pixels[i], pixels[i + 1], pixels[i + 2]];
          if (r > g + 25 && g > b + 25) objectPixels += 1;
          else if (r + g + b < 3 * 0x90) darkPixels += 1;
        }
        const total = pixels.length / 4;
        return { ...stats, objectPixelFraction: objectPixels / total, darkPixelFraction: darkPixels / total };
      });
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  process.stdout.write(JSON.stringify(out));
}

main().catch((error) => {
  process.stderr.write(String(error.stack || error) + '\n');
  process.exit(1);
});
