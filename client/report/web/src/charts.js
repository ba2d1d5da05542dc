// Small SVG charts for the report: a stacked histogram per metric and a per-style strip plot.
// Hand-written rather than a charting library: a few hundred lines keep the report small and
// every mark is an SVG element that a test can count.
import { formatNumber, shortStyle, styleColor, svg } from './format.js';

const WIDTH = 420;
const HEIGHT = 200;
const MARGIN = { left: 44, right: 12, top: 12, bottom: 36 };

function niceTicks(lo, hi, count) {
  if (!(hi > lo)) return [lo];
  const step = Math.pow(10, Math.floor(Math.log10((hi - lo) / count)));
  const err = ((hi - lo) / count) / step;
  const nice = step * (err >= 7.5 ? 10 : err >= 3.5 ? 5 : err >= 1.5 ? 2 : 1);
  const ticks = [];
  for (let t = Math.ceil(lo / nice) * nice; t <= hi + nice * 1e-9; t += nice) ticks.push(t);
  return ticks;
}

function axes(root, x0, x1, yMax, xLabel, xTicks, xFormat) {
  const w = WIDTH - MARGIN.left - MARGIN.right;
  const h = HEIGHT - MARGIN.top - MARGIN.bottom;
  const g = svg('g', { class: 'axes' });
  g.append(svg('line', { x1: MARGIN.left, y1: MARGIN.top + h, x2: MARGIN.left + w, y2: MARGIN.top + h }));
  g.append(svg('line', { x1: MARGIN.left, y1: MARGIN.top, x2: MARGIN.left, y2: MARGIN.top + h }));
  for (const t of xTicks) {
    const x = MARGIN.left + ((t - x0) / (x1 - x0 || 1)) * w;
    g.append(svg('line', { x1: x, y1: MARGIN.top + h, x2: x, y2: MARGIN.top + h + 4 }));
    g.append(svg('text', { x, y: MARGIN.top + h + 15, 'text-anchor': 'middle' }, xFormat(t)));
  }
  for (const t of niceTicks(0, yMax, 4).filter(Number.isInteger)) {  // counts
    const y = MARGIN.top + h - (t / (yMax || 1)) * h;
    g.append(svg('text', { x: MARGIN.left - 6, y: y + 4, 'text-anchor': 'end' }, formatNumber(t)));
  }
  g.append(svg('text', { x: MARGIN.left + w / 2, y: HEIGHT - 4, 'text-anchor': 'middle', class: 'label' }, xLabel));
  root.append(g);
}

// series: [{style, values: [numbers]}]; stacked bars, one colour per style.
export function histogram({ title, unit, series, styles, bins = 16 }) {
  const all = series.flatMap((s) => s.values).filter(Number.isFinite);
  const root = svg('svg', { viewBox: `0 0 ${WIDTH} ${HEIGHT}`, class: 'chart histogram', role: 'img' });
  root.append(svg('title', {}, title));
  if (all.length === 0) {
    root.append(svg('text', { x: WIDTH / 2, y: HEIGHT / 2, 'text-anchor': 'middle', class: 'empty' }, 'not recorded'));
    return root;
  }
  let lo = Math.min(...all);
  let hi = Math.max(...all);
  if (hi === lo) {
    const pad = Math.abs(lo) * 0.05 || 1e-3;
    lo -= pad;
    hi += pad;
  }
  const width = (hi - lo) / bins;
  const counts = series.map((s) => {
    const c = new Array(bins).fill(0);
    for (const v of s.values) {
      if (!Number.isFinite(v)) continue;
      c[Math.min(bins - 1, Math.floor((v - lo) / width))] += 1;
    }
    return c;
  });
  const totals = new Array(bins).fill(0).map((_, b) => counts.reduce((sum, c) => sum + c[b], 0));
  const yMax = Math.max(...totals);
  const w = WIDTH - MARGIN.left - MARGIN.right;
  const h = HEIGHT - MARGIN.top - MARGIN.bottom;
  axes(root, lo, hi, yMax, unit ? `${title} (${unit})` : title, niceTicks(lo, hi, 5), formatNumber);
  const bars = svg('g', { class: 'bars' });
  for (let b = 0; b < bins; b += 1) {
    let stacked = 0;
    series.forEach((s, i) => {
      const n = counts[i][b];
      if (n === 0) return;
      const x = MARGIN.left + (b / bins) * w;
      const barH = (n / yMax) * h;
      const y = MARGIN.top + h - ((stacked + n) / yMax) * h;
      const bar = svg('rect', {
        x: x + 0.5, y, width: Math.max(1, w / bins - 1), height: barH,
        fill: styleColor(styles, s.style), class: 'bar',
      });
      bar.append(svg('title', {}, `${shortStyle(s.style)}: ${n} in [${formatNumber(lo + b * width)}, ${formatNumber(lo + (b + 1) * width)})`));
      bars.append(bar);
      stacked += n;
    });
  }
  root.append(bars);
  return root;
}

// One row per style, a dot per value on a log10 axis (residuals span many decades), with the
// median marked.
export function stripPlot({ title, unit, series, styles }) {
  const rowH = 26;
  const height = MARGIN.top + rowH * Math.max(1, series.length) + MARGIN.bottom;
  const root = svg('svg', { viewBox: `0 0 ${WIDTH} ${height}`, class: 'chart strip', role: 'img' });
  root.append(svg('title', {}, title));
  const floor = 1e-12;  // zero residuals (exact equilibrium) are drawn at the left edge
  const all = series.flatMap((s) => s.values).filter(Number.isFinite).map((v) => Math.max(floor, Math.abs(v)));
  if (all.length === 0) {
    root.append(svg('text', { x: WIDTH / 2, y: height / 2, 'text-anchor': 'middle', class: 'empty' }, 'not recorded'));
    return root;
  }
  const left = 96;
  const w = WIDTH - left - MARGIN.right;
  let lo = Math.floor(Math.log10(Math.min(...all)));
  let hi = Math.ceil(Math.log10(Math.max(...all)));
  if (hi === lo) hi = lo + 1;
  const xOf = (v) => left + ((Math.log10(Math.max(floor, Math.abs(v))) - lo) / (hi - lo)) * w;
  const axis = svg('g', { class: 'axes' });
  const bottom = MARGIN.top + rowH * series.length;
  axis.append(svg('line', { x1: left, y1: bottom, x2: left + w, y2: bottom }));
  const step = Math.max(1, Math.ceil((hi - lo) / 6));
  for (let e = lo; e <= hi; e += step) {
    const x = left + ((e - lo) / (hi - lo)) * w;
    axis.append(svg('line', { x1: x, y1: MARGIN.top, x2: x, y2: bottom, class: 'grid' }));
    axis.append(svg('text', { x, y: bottom + 15, 'text-anchor': 'middle' }, `1e${e}`));
  }
  axis.append(svg('text', { x: left + w / 2, y: height - 4, 'text-anchor': 'middle', class: 'label' }, unit ? `${title} (${unit}, log scale)` : `${title} (log scale)`));
  root.append(axis);
  series.forEach((s, row) => {
    const y = MARGIN.top + rowH * row + rowH / 2;
    root.append(svg('text', { x: left - 6, y: y + 4, 'text-anchor': 'end', class: 'row-label' }, shortStyle(s.style)));
    const values = s.values.filter(Number.isFinite);
    for (const v of values) {
      const dot = svg('circle', { cx: xOf(v), cy: y, r: 3.5, fill: styleColor(styles, s.style), class: 'dot' });
      dot.append(svg('title', {}, formatNumber(v)));
      root.append(dot);
    }
    if (values.length) {
      const sorted = [...values].sort((a, b) => a - b);
      const median = sorted[Math.floor(sorted.length / 2)];
      root.append(svg('line', { x1: xOf(median), x2: xOf(median), y1: y - 9, y2: y + 9, class: 'median' }));
    }
  });
  return root;
}
