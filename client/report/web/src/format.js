// Number and text formatting shared by the report and the viewer.

// Four significant digits, without trailing zeros; "–" for missing values.
export function formatNumber(value) {
  if (value === undefined || value === null || Number.isNaN(value)) return '–';
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e5 || magnitude < 1e-3) return value.toExponential(2);
  return String(Number(value.toPrecision(4)));
}

export function formatPercent(rate) {
  return `${Math.round(rate * 100)}%`;
}

// An element with attributes and children (strings become text nodes).
export function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (name === 'class') node.className = value;
    else if (name === 'text') node.textContent = value;
    else if (name.startsWith('on')) node.addEventListener(name.slice(2), value);
    else node.setAttribute(name, value);
  }
  for (const child of children) {
    if (child === null || child === undefined) continue;
    node.append(typeof child === 'string' ? document.createTextNode(child) : child);
  }
  return node;
}

const SVG_NS = 'http://www.w3.org/2000/svg';
export function svg(tag, attributes = {}, text) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

// The style's short name: "graspd.style.three_point" -> "three_point".
export function shortStyle(style) {
  return style.replace(/^graspd\.style\./, '');
}

// Colours per style, fixed by order so the charts and the tables agree.
const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
export function styleColor(styles, style) {
  const index = styles.indexOf(style);
  return PALETTE[(index < 0 ? 0 : index) % PALETTE.length];
}

export const OUTCOME_CLASS = {
  HELD: 'held',
  SLIPPED: 'slipped',
  DROPPED: 'dropped',
};
