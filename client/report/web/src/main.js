// The report page's entry point: reads the JSON that graspctl embedded and draws the report,
// or one trial's viewer (graspctl view), or a single frame for a screenshot (graspctl render).
import { renderReport } from './report.js';
import { GraspViewer } from './viewer.js';

function readData() {
  const element = document.getElementById('graspd-data');
  return JSON.parse(element.textContent);
}

function main() {
  const data = readData();
  const app = document.getElementById('app');
  const mode = document.body.dataset.mode || 'report';
  if (mode === 'report') {
    renderReport(app, data);
  } else {
    const id = data.only_trial;
    const viewer = new GraspViewer(app, data, { controls: mode === 'viewer', fill: true });
    window.graspdViewer = viewer;
    viewer.show(id, { at: new URLSearchParams(location.hash.slice(1)).get('at') || 'close' });
  }
  document.body.dataset.ready = 'true';
}

main();
