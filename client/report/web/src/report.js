// The campaign report: settings, the success heat map, metric distributions, the paper's
// residuals per style, time per trial, the trial table and one 3D viewer for the trial picked.
import { histogram, stripPlot } from './charts.js';
import {
  element, formatNumber, formatPercent, OUTCOME_CLASS, shortStyle, styleColor, svg,
} from './format.js';
import { GraspViewer } from './viewer.js';

function section(title, ...children) {
  return element('section', { class: 'card' }, element('h2', { text: title }), ...children);
}

function settingsTable(campaign) {
  const s = campaign.settings || {};
  const rows = [
    ['campaign', `${campaign.name} (${(campaign.hash || '').slice(0, 12)})`],
    ['file', campaign.source_path || '–'],
    ['created', campaign.created_at || '–'],
    ['mode', s.mode || 'physics'],
    ['hand preset', s.hand_preset || 'bh8_282 (default)'],
    ['seed', String(s.seed ?? '–')],
    ['objects', (s.objects || []).map((o) => o.name).join(', ')],
    ['styles', (s.styles || []).map((st) => {
      const options = st.options ? ` ${JSON.stringify(st.options)}` : '';
      return `${st.plugin}${st.max_candidates ? ` ×${st.max_candidates}` : ''}${options}`;
    }).join('; ')],
    ['friction μ', (s.friction || []).join(', ')],
    ['poses', JSON.stringify(s.poses || {})],
    ['protocol', JSON.stringify(s.protocol || {})],
    ['trajectory', JSON.stringify(s.trajectory || {})],
  ];
  const table = element('table', { class: 'settings' });
  for (const [name, value] of rows) {
    table.append(element('tr', {}, element('th', { text: name }), element('td', { text: value })));
  }
  return table;
}

function heatColor(rate) {
  // red (0%) -> amber -> green (100%)
  return `hsl(${Math.round(rate * 120)}, 65%, ${48 + Math.round(rate * 4)}%)`;
}

function heatMap(data) {
  const { objects, styles } = data;
  const cell = { w: 128, h: 40 };
  const left = 150;
  const top = 40;
  const width = left + cell.w * styles.length + 10;
  const height = top + cell.h * objects.length + 10;
  const root = svg('svg', { viewBox: `0 0 ${width} ${height}`, class: 'heatmap', role: 'img', width, height });
  root.append(svg('title', {}, 'success rate per object and style'));
  const byKey = new Map(data.summary.map((row) => [`${row.object}\u0000${row.style}`, row]));
  styles.forEach((style, c) => {
    root.append(svg('text', { x: left + cell.w * (c + 0.5), y: top - 12, 'text-anchor': 'middle', class: 'col-label' }, shortStyle(style)));
  });
  objects.forEach((object, r) => {
    root.append(svg('text', { x: left - 8, y: top + cell.h * (r + 0.5) + 4, 'text-anchor': 'end', class: 'row-label' }, object));
    styles.forEach((style, c) => {
      const row = byKey.get(`${object}\u0000${style}`);
      const x = left + cell.w * c;
      const y = top + cell.h * r;
      const trials = row ? row.trials : 0;
      const rect = svg('rect', {
        x: x + 1, y: y + 1, width: cell.w - 2, height: cell.h - 2, rx: 3,
        class: trials ? 'heat-cell' : 'heat-cell empty',
        fill: trials ? heatColor(row.success_rate) : '#e4e4e4',
        'data-object': object, 'data-style': style,
        'data-rate': trials ? String(row.success_rate) : '',
      });
      rect.append(svg('title', {}, trials
        ? `${object} / ${shortStyle(style)}: ${row.held} of ${trials} trials held`
        : `${object} / ${shortStyle(style)}: no trials (${row && row.items_failed ? 'failed items' : 'no candidates'})`));
      root.append(rect);
      const label = trials ? `${formatPercent(row.success_rate)}  ${row.held}/${trials}` : 'no candidates';
      root.append(svg('text', { x: x + cell.w / 2, y: y + cell.h / 2 + 4, 'text-anchor': 'middle', class: trials ? 'cell-label' : 'cell-label muted' }, label));
    });
  });
  return root;
}

function legend(styles) {
  return element('div', { class: 'legend' }, ...styles.map((style) => element('span', {},
    element('i', { style: `background:${styleColor(styles, style)}` }), shortStyle(style))));
}

function seriesOf(data, trials, metric) {
  return data.styles.map((style) => ({
    style,
    values: trials.filter((t) => t.style === style && typeof t.metrics[metric] === 'number')
      .map((t) => t.metrics[metric]),
  }));
}

// GWS volume is a planning metric (compute_gws_volume); the trial may report its own too.
function firstPresent(data, names) {
  return names.find((name) => data.trials.some((t) => typeof t.metrics[name] === 'number')) || names[0];
}

function chartBox(title, chart, note) {
  return element('figure', { class: 'chart-box' }, element('figcaption', { text: title }), chart,
    note ? element('p', { class: 'note', text: note }) : null);
}

function distributions(data) {
  const simulated = data.trials.filter((t) => (t.metrics.simulated_s || 0) > 0);
  const gws = firstPresent(data, ['gws_volume', 'plan.gws_volume']);
  const grid = element('div', { class: 'chart-grid' });
  const add = (title, metric, unit, trials, note) => grid.append(chartBox(title,
    histogram({ title: metric, unit, series: seriesOf(data, trials, metric), styles: data.styles }), note));
  add('ε (epsilon L1) on the trial’s contacts', 'epsilon_l1', '', data.trials);
  add('ε (epsilon L1) planned', 'plan.epsilon_l1', '', data.trials);
  add('GWS volume', gws, 'N^6', data.trials,
    'needs the style option compute_gws_volume: true');
  add('slip distance', 'slip_distance_m', 'm', simulated);
  add('slip rotation', 'slip_rotation_rad', 'rad', simulated);
  add('peak penetration', 'peak_penetration_m', 'm', simulated);
  return grid;
}

function residuals(data) {
  const grid = element('div', { class: 'chart-grid' });
  grid.append(chartBox('force residual |Σ fᵢ| (eq. 44)', stripPlot({
    title: 'plan.force_residual', unit: 'N per unit force', series: seriesOf(data, data.trials, 'plan.force_residual'), styles: data.styles,
  })));
  grid.append(chartBox('moment residual |Σ pᵢ × fᵢ| (eq. 44)', stripPlot({
    title: 'plan.moment_residual', unit: 'N m per unit force', series: seriesOf(data, data.trials, 'plan.moment_residual'), styles: data.styles,
  })));
  return grid;
}

function timing(data) {
  const grid = element('div', { class: 'chart-grid' });
  const simulated = data.trials.filter((t) => (t.metrics.simulated_s || 0) > 0);
  grid.append(chartBox('compute time per trial', histogram({
    title: 'wall_s', unit: 's', series: seriesOf(data, data.trials, 'wall_s'), styles: data.styles,
  })));
  grid.append(chartBox('simulated time per trial', histogram({
    title: 'simulated_s', unit: 's', series: seriesOf(data, simulated, 'simulated_s'), styles: data.styles,
  })));
  const table = element('table', { class: 'numbers' },
    element('tr', {}, ...['style', 'trials', 'mean wall s', 'total wall s', 'mean simulated s'].map((h) => element('th', { text: h }))));
  for (const style of data.styles) {
    const ts = data.trials.filter((t) => t.style === style);
    const wall = ts.map((t) => t.metrics.wall_s || 0);
    const sim = ts.map((t) => t.metrics.simulated_s || 0);
    const sum = (v) => v.reduce((a, b) => a + b, 0);
    table.append(element('tr', {}, element('td', { text: shortStyle(style) }), element('td', { text: String(ts.length) }),
      element('td', { text: formatNumber(ts.length ? sum(wall) / ts.length : NaN) }),
      element('td', { text: formatNumber(sum(wall)) }),
      element('td', { text: formatNumber(ts.length ? sum(sim) / ts.length : NaN) })));
  }
  grid.append(element('figure', { class: 'chart-box' }, element('figcaption', { text: 'per style' }), table));
  return grid;
}

function trialTable(data, onView) {
  const headers = ['#', 'trial', 'object', 'style', 'cand.', 'μ', 'outcome', 'ε trial', 'ε plan', 'slip m', 'wall s', ''];
  const table = element('table', { class: 'trials' }, element('tr', {}, ...headers.map((h) => element('th', { text: h }))));
  const dbName = data.database || 'RESULTS.sqlite';
  for (const t of data.trials) {
    const link = t.has_scene
      ? element('a', { href: `#trial=${t.id}`, class: 'view-link', onclick: (e) => { e.preventDefault(); onView(t.id); } }, 'view 3D')
      : element('span', { class: 'muted', title: t.has_trajectory ? 'not embedded: see graspctl view' : 'no trajectory recorded (campaign trajectory: {rate_hz: 30})' },
        t.has_trajectory ? `graspctl view ${dbName} ${t.id}` : 'no trajectory');
    table.append(element('tr', { id: `trial-${t.id}` },
      element('td', { text: String(t.n) }),
      element('td', { class: 'mono', text: t.id }),
      element('td', { text: t.object }),
      element('td', { text: shortStyle(t.style) }),
      element('td', { text: String(t.candidate_index) }),
      element('td', { text: formatNumber(t.friction) }),
      element('td', { class: `outcome ${OUTCOME_CLASS[t.outcome] || ''}`, text: t.outcome, title: t.reason || '' }),
      element('td', { text: formatNumber(t.metrics.epsilon_l1) }),
      element('td', { text: formatNumber(t.metrics['plan.epsilon_l1']) }),
      element('td', { text: formatNumber(t.metrics.slip_distance_m) }),
      element('td', { text: formatNumber(t.metrics.wall_s) }),
      element('td', {}, link)));
  }
  return table;
}

export function renderReport(app, data) {
  const trials = data.trials;
  const held = trials.filter((t) => t.outcome === 'HELD').length;
  app.append(element('header', { class: 'top' },
    element('h1', { text: `graspd campaign report: ${data.campaign.name}` }),
    element('p', { class: 'lead', text: `${data.summary.reduce((n, r) => n + r.items, 0)} work items, ${trials.length} trials, ${held} held (${trials.length ? formatPercent(held / trials.length) : '–'}). ${Object.keys(data.scenes).length} trials with a 3D scene.` })));
  for (const note of data.notes || []) app.append(element('p', { class: 'warning', text: note }));

  app.append(section('Success rate per object × style', heatMap(data),
    element('p', { class: 'note', text: 'A trial is one candidate grasp lifted in the simulator; success = HELD. Grey: the style found no candidate.' })));

  const viewerHost = element('div', { class: 'viewer-host' });
  const viewerSection = section('3D viewer', viewerHost);
  app.append(viewerSection);
  let viewer = null;
  const sceneIds = trials.filter((t) => t.has_scene).map((t) => t.id);
  if (sceneIds.length) {
    viewer = new GraspViewer(viewerHost, data, { controls: true, fill: false });
    window.graspdViewer = viewer;
  } else {
    viewerHost.append(element('p', { class: 'note', text: 'No trajectories in this database: run the campaign with trajectory: {rate_hz: 30} to see the grasps in 3D.' }));
  }
  const show = (id) => {
    if (!viewer) return;
    viewer.show(id);
    history.replaceState(null, '', `#trial=${id}`);
    viewerSection.scrollIntoView({ block: 'start' });
  };

  app.append(section('Distributions', legend(data.styles), distributions(data)));
  app.append(section('The paper’s residuals per style (planned contacts)', legend(data.styles), residuals(data)));
  app.append(section('Time per trial', legend(data.styles), timing(data)));
  app.append(section('Trials', trialTable(data, show)));
  app.append(section('Campaign settings', settingsTable(data.campaign)));
  const missing = Object.entries(data.missing_meshes || {});
  if (missing.length) {
    app.append(element('p', { class: 'warning', text: `Objects drawn without a mesh: ${missing.map(([n, why]) => `${n}: ${why}`).join('; ')}` }));
  }

  if (viewer) {
    const fromHash = new URLSearchParams(location.hash.slice(1)).get('trial');
    viewer.show(sceneIds.includes(fromHash) ? fromHash : sceneIds[0]);
  }
  window.graspdReport = {
    heatCells: () => document.querySelectorAll('svg.heatmap rect.heat-cell').length,
    filledHeatCells: () => document.querySelectorAll('svg.heatmap rect.heat-cell:not(.empty)').length,
    trialRows: () => document.querySelectorAll('table.trials tr[id^="trial-"]').length,
    viewLinks: () => document.querySelectorAll('a.view-link').length,
    show,
  };
}
