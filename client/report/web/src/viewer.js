// The 3D grasp viewer: replays one trial's trajectory with three.js.
//
// Everything it draws comes posed from graspctl (client/report/report_data.h): per sample, the
// body pose X_WB of each of the hand's nine links and the object pose X_WO; the link shapes
// once (the boxes and palm cylinder the physics simulated); the object's surface mesh in O;
// the planned contacts (in O) and, when the database has them, the trial's own contacts. The
// viewer does no kinematics: it sets poses. World frame W has +z up. Sizes in metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { element, formatNumber, OUTCOME_CLASS, shortStyle } from './format.js';

const COLORS = {
  palm: 0x5c636a,
  F1: 0x868e96,
  F2: 0x7d8a99,
  F3: 0x8a8f80,
  object: 0xe0a43a,
  planned: 0xd6336c,
  real: 0x2f9e44,
  ghost: 0x4263eb,
};
const CONTACT_RADIUS_M = 0.003;
const NORMAL_LENGTH_M = 0.025;
const CONE_HEIGHT_M = 0.015;

function fingerOf(name) {
  const match = /^(F[123])/.exec(name);
  return match ? match[1] : 'palm';
}

function setPose(object, pose) {
  object.position.set(pose[0], pose[1], pose[2]);
  object.quaternion.set(pose[3], pose[4], pose[5], pose[6]);
}

// A link's shapes in its body frame B, as one group.
function linkGroup(link, material, kind) {
  const group = new THREE.Group();
  group.name = link.name;
  group.userData.kind = kind;
  for (const box of link.boxes) {
    const [hx, hy, hz] = box.half_m;
    const mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * hx, 2 * hy, 2 * hz), material);
    mesh.position.set(...box.center_m);
    group.add(mesh);
  }
  if (link.cylinder) {
    const c = link.cylinder;
    const mesh = new THREE.Mesh(
      new THREE.CylinderGeometry(c.radius_m, c.radius_m, 2 * c.half_height_m, 48), material);
    mesh.rotation.x = Math.PI / 2;  // three's cylinders stand on y; the palm's axis is z
    mesh.position.set(...c.center_m);
    group.add(mesh);
  }
  return group;
}

function vector(v) {
  return new THREE.Vector3(v[0], v[1], v[2]);
}

// A contact point, its outward normal and its friction cone (apex at the point, opening
// outward along the normal with half-angle atan(mu)), in the object frame.
function contactGroup(contact, mu, source) {
  const color = source === 'planned' ? COLORS.planned : COLORS.real;
  const group = new THREE.Group();
  group.userData = { kind: 'contact', source, link: contact.link };
  const p = vector(contact.position_m);
  const n = vector(contact.normal).normalize();
  // Drawn over everything: contacts sit between finger and object, where both would hide them.
  const dot = new THREE.Mesh(new THREE.SphereGeometry(CONTACT_RADIUS_M, 16, 12),
    new THREE.MeshBasicMaterial({ color, depthTest: false, transparent: true, opacity: 0.95 }));
  dot.renderOrder = 10;
  dot.position.copy(p);
  group.add(dot);
  const arrow = new THREE.ArrowHelper(n, p, NORMAL_LENGTH_M, color, 0.006, 0.003);
  arrow.userData.kind = 'normal';
  arrow.traverse((part) => {
    if (part.material) { part.material.depthTest = false; part.material.transparent = true; }
    part.renderOrder = 10;
  });
  group.add(arrow);
  const coneGeometry = new THREE.ConeGeometry(Math.max(1e-4, mu * CONE_HEIGHT_M), CONE_HEIGHT_M, 24, 1, true);
  coneGeometry.translate(0, -CONE_HEIGHT_M / 2, 0);  // apex at the origin, base at -y
  const cone = new THREE.Mesh(coneGeometry, new THREE.MeshBasicMaterial({
    color, transparent: true, opacity: 0.22, side: THREE.DoubleSide, depthWrite: false, depthTest: false,
  }));
  cone.renderOrder = 9;
  cone.userData.kind = 'friction-cone';
  cone.quaternion.setFromUnitVectors(new THREE.Vector3(0, -1, 0), n);
  cone.position.copy(p);
  group.add(cone);
  return group;
}

function disposeTree(object) {
  object.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material && !o.material.userData.shared) o.material.dispose();
  });
}

export class GraspViewer {
  constructor(host, data, { controls = true, fill = false } = {}) {
    this.data = data;
    this.fill = fill;
    this.framesDrawn = 0;
    this.root = element('div', { class: fill ? 'viewer fill' : 'viewer' });
    this.canvasHost = element('div', { class: 'viewer-canvas' });
    this.caption = element('div', { class: 'viewer-caption' });
    this.canvasHost.append(this.caption);
    this.root.append(this.canvasHost);
    host.append(this.root);

    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.canvasHost.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf3f5f7);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.005, 20);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(0.6, -0.8, 1.4);
    this.scene.add(sun);
    this.grid = new THREE.GridHelper(1, 20, 0xb0b6bd, 0xd5d9dd);
    this.grid.rotation.x = Math.PI / 2;  // the grid in W's xy plane
    this.scene.add(this.grid);

    this.hand = new THREE.Group();
    this.hand.name = 'hand';
    this.links = [];
    if (data.hand) {
      for (const link of data.hand.links) {
        const material = new THREE.MeshStandardMaterial({
          color: COLORS[fingerOf(link.name)], metalness: 0.35, roughness: 0.55,
        });
        const group = linkGroup(link, material, 'hand-link');
        this.links.push(group);
        this.hand.add(group);
      }
    }
    this.scene.add(this.hand);
    this.objectFrame = new THREE.Group();  // O, posed per sample
    this.objectFrame.name = 'object';
    this.scene.add(this.objectFrame);
    this.trialNodes = new THREE.Group();  // mesh, contacts, planned hand: rebuilt per trial
    this.objectFrame.add(this.trialNodes);

    this.controls = null;
    if (controls) {
      this.controls = new OrbitControls(this.camera, this.renderer.domElement);
      this.controls.addEventListener('change', () => this.requestRender());
      this.buildPanel();
    }
    this.resize();
    window.addEventListener('resize', () => { this.resize(); this.requestRender(); });
  }

  buildPanel() {
    this.slider = element('input', { type: 'range', min: '0', max: '0', step: '1', value: '0', class: 'time-slider', 'aria-label': 'time' });
    this.slider.addEventListener('input', () => this.setSample(Number(this.slider.value)));
    this.timeLabel = element('span', { class: 'time-label mono' });
    this.playButton = element('button', { type: 'button', onclick: () => this.togglePlay() }, 'play');
    const toggle = (label, checked, onChange) => {
      const box = element('input', { type: 'checkbox' });
      box.checked = checked;
      box.addEventListener('change', () => { onChange(box.checked); this.requestRender(); });
      return element('label', { class: 'toggle' }, box, label);
    };
    this.showPlanned = true;
    this.showGhost = true;
    this.showReal = true;
    const bar = element('div', { class: 'viewer-bar' }, this.playButton, this.slider, this.timeLabel,
      toggle('planned contacts', true, (on) => { this.showPlanned = on; this.applyVisibility(); }),
      this.realToggle = toggle('trial contacts', true, (on) => { this.showReal = on; this.applyVisibility(); }),
      toggle('planned hand', true, (on) => { this.showGhost = on; this.applyVisibility(); }));
    this.events = element('ol', { class: 'events' });
    this.info = element('div', { class: 'viewer-info' });
    this.root.append(bar, element('div', { class: 'viewer-side' }, this.info, this.events));
  }

  resize() {
    const width = this.fill ? window.innerWidth : Math.max(320, this.canvasHost.clientWidth || 900);
    const height = this.fill ? window.innerHeight - (this.controls ? 150 : 0) : 520;
    this.renderer.setSize(width, Math.max(240, height));
    this.camera.aspect = width / Math.max(240, height);
    this.camera.updateProjectionMatrix();
  }

  clearTrial() {
    for (const child of [...this.trialNodes.children]) {
      this.trialNodes.remove(child);
      disposeTree(child);
    }
  }

  show(id, { at = 'close' } = {}) {
    const scene = this.data.scenes[id];
    const trial = this.data.trials.find((t) => t.id === id);
    if (!scene || !trial) throw new Error(`no scene for trial ${id}`);
    this.stopPlay();
    this.clearTrial();
    this.sceneData = scene;
    this.trial = trial;

    const mesh = this.data.meshes[scene.object];
    if (mesh) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(mesh.positions_m, 3));
      geometry.setIndex(mesh.triangles);
      geometry.computeVertexNormals();
      const objectMesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({
        color: COLORS.object, roughness: 0.6, metalness: 0.05,
        side: mesh.closed ? THREE.FrontSide : THREE.DoubleSide,
      }));
      objectMesh.userData.kind = 'object-mesh';
      this.trialNodes.add(objectMesh);
    }
    const mu = scene.friction || 0.5;
    for (const contact of scene.planned.contacts) this.trialNodes.add(contactGroup(contact, mu, 'planned'));
    for (const contact of scene.real_contacts || []) this.trialNodes.add(contactGroup(contact, mu, 'real'));
    const ghost = new THREE.Group();
    ghost.userData.kind = 'planned-hand';
    const ghostMaterial = new THREE.MeshBasicMaterial({
      color: COLORS.ghost, transparent: true, opacity: 0.16, depthWrite: false,
    });
    (this.data.hand ? this.data.hand.links : []).forEach((link, j) => {
      const group = linkGroup(link, ghostMaterial, 'planned-link');
      setPose(group, scene.planned.links[j]);
      ghost.add(group);
    });
    this.trialNodes.add(ghost);
    this.applyVisibility();

    const index = this.sampleAt(at);
    this.frameCamera(index);
    if (this.slider) {
      this.realToggle.hidden = !scene.real_contacts;
      this.slider.max = String(scene.t_s.length - 1);
      this.slider.value = String(index);
      this.fillSide();
    }
    this.caption.replaceChildren(
      element('strong', { text: `${trial.object} / ${shortStyle(trial.style)} #${trial.candidate_index}` }),
      ' ',
      element('span', { class: `outcome ${OUTCOME_CLASS[trial.outcome] || ''}`, text: trial.outcome }),
      element('span', { class: 'mono', text: `  ${trial.id}  μ ${formatNumber(trial.friction)}` }),
      element('div', { class: 'caption-legend' },
        element('span', { class: 'swatch planned' }), 'planned contacts  ',
        scene.real_contacts ? element('span', { class: 'swatch real' }) : null,
        scene.real_contacts ? 'trial contacts  ' : null,
        element('span', { class: 'swatch ghost' }), 'planned hand pose'));
    this.setSample(index);
    this.render();  // one frame now, so a screenshot or a test sees it without waiting
  }

  // The sample index for "close" (the end of closing), "end", "start" or a time in seconds.
  sampleAt(at) {
    const t = this.sceneData.t_s;
    let target = t[t.length - 1];
    if (at === 'start') target = t[0];
    else if (at === 'close') {
      const closed = this.sceneData.events.find((e) => e.what.startsWith('closing done'));
      if (closed) target = closed.t_s || 0;
    } else if (at !== 'end' && Number.isFinite(Number(at))) target = Number(at);
    let best = 0;
    for (let i = 0; i < t.length; i += 1) if (Math.abs(t[i] - target) < Math.abs(t[best] - target)) best = i;
    return best;
  }

  frameCamera(index) {
    const objectPose = this.sceneData.object_pose[index];
    const target = new THREE.Vector3(objectPose[0], objectPose[1], objectPose[2]);
    const palm = this.sceneData.links[index][0];
    const approach = new THREE.Vector3(0, 0, 1).applyQuaternion(
      new THREE.Quaternion(palm[3], palm[4], palm[5], palm[6]));
    const up = new THREE.Vector3(0, 0, 1);
    const side = new THREE.Vector3().crossVectors(approach, up);
    if (side.length() < 0.3) side.set(1, -1, 0);
    side.normalize();
    const direction = side.add(approach.multiplyScalar(0.35)).add(up.multiplyScalar(0.45)).normalize();
    const mesh = this.data.meshes[this.sceneData.object];
    let radius = 0.06;
    if (mesh) {
      let r2 = 0;
      for (let i = 0; i < mesh.positions_m.length; i += 3) {
        r2 = Math.max(r2, mesh.positions_m[i] ** 2 + mesh.positions_m[i + 1] ** 2 + mesh.positions_m[i + 2] ** 2);
      }
      radius = Math.max(0.04, Math.sqrt(r2));
    }
    const distance = (radius + 0.12) / Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2));
    this.camera.position.copy(target).addScaledVector(direction, distance * 0.6);
    this.camera.lookAt(target);
    this.grid.position.set(target.x, target.y, Math.min(0, target.z - radius));
    if (this.controls) {
      this.controls.target.copy(target);
      this.controls.update();
    }
  }

  fillSide() {
    const t = this.trial;
    const m = t.metrics;
    this.info.replaceChildren(element('table', { class: 'numbers' },
      ...[
        ['outcome', t.outcome], ['reason', t.reason || '–'], ['score', formatNumber(t.score)],
        ['ε trial / plan', `${formatNumber(m.epsilon_l1)} / ${formatNumber(m['plan.epsilon_l1'])}`],
        ['slip', `${formatNumber(m.slip_distance_m)} m, ${formatNumber(m.slip_rotation_rad)} rad`],
        ['contacts at close', String(m.contacts_at_close ?? '–')],
        ['planned contacts', String(this.sceneData.planned.contacts.length)],
        ['samples', String(this.sceneData.t_s.length)],
      ].map(([k, v]) => element('tr', {}, element('th', { text: k }), element('td', { text: v })))));
    this.events.replaceChildren(...this.sceneData.events.map((e) =>
      element('li', { 'data-t': String(e.t_s || 0) }, element('span', { class: 'mono', text: `${formatNumber(e.t_s || 0)} s ` }), e.what)));
  }

  applyVisibility() {
    for (const node of this.trialNodes.children) {
      const kind = node.userData.kind;
      if (kind === 'contact') node.visible = node.userData.source === 'planned' ? this.showPlanned !== false : this.showReal !== false;
      if (kind === 'planned-hand') node.visible = this.showGhost !== false;
    }
  }

  setSample(index) {
    const s = this.sceneData;
    this.index = Math.max(0, Math.min(s.t_s.length - 1, index));
    const poses = s.links[this.index];
    this.links.forEach((group, j) => setPose(group, poses[j]));
    setPose(this.objectFrame, s.object_pose[this.index]);
    const t = s.t_s[this.index];
    if (this.slider) {
      this.slider.value = String(this.index);
      this.timeLabel.textContent = `t = ${t.toFixed(3)} s  contacts ${s.contact_count[this.index] ?? 0}`;
      let current = null;
      for (const li of this.events.children) {
        li.classList.remove('current');
        if (Number(li.dataset.t) <= t + 1e-9) current = li;
      }
      if (current) current.classList.add('current');
    }
    this.requestRender();
  }

  togglePlay() {
    if (this.playing) { this.stopPlay(); return; }
    const s = this.sceneData;
    if (this.index >= s.t_s.length - 1) this.setSample(0);
    this.playing = true;
    this.playButton.textContent = 'pause';
    let last = performance.now();
    let t = s.t_s[this.index];
    const step = (now) => {
      if (!this.playing) return;
      t += (now - last) / 1000;
      last = now;
      let i = this.index;
      while (i < s.t_s.length - 1 && s.t_s[i + 1] <= t) i += 1;
      this.setSample(i);
      if (i >= s.t_s.length - 1) { this.stopPlay(); return; }
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  stopPlay() {
    this.playing = false;
    if (this.playButton) this.playButton.textContent = 'play';
  }

  requestRender() {
    if (this.renderPending) return;
    this.renderPending = true;
    requestAnimationFrame(() => { this.renderPending = false; this.render(); });
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.framesDrawn += 1;
  }

  // What three.js has in the scene graph now (for tests and curious users), counted from the
  // scene itself, not from the data it was built from.
  stats() {
    const count = { handLinks: 0, plannedLinks: 0, plannedContacts: 0, realContacts: 0, normals: 0, frictionCones: 0, objectTriangles: 0, meshes: 0 };
    const visible = (o) => { for (let n = o; n; n = n.parent) if (!n.visible) return false; return true; };
    this.scene.traverse((o) => {
      if (!visible(o)) return;
      const kind = o.userData.kind;
      if (kind === 'hand-link' && o.children.length > 0) count.handLinks += 1;
      if (kind === 'planned-link' && o.children.length > 0) count.plannedLinks += 1;
      if (kind === 'contact') count[o.userData.source === 'planned' ? 'plannedContacts' : 'realContacts'] += 1;
      if (kind === 'normal') count.normals += 1;
      if (kind === 'friction-cone') count.frictionCones += 1;
      if (kind === 'object-mesh') count.objectTriangles += o.geometry.index.count / 3;
      if (o.isMesh) count.meshes += 1;
    });
    const info = this.renderer.info.render;
    return {
      ...count,
      trial: this.trial ? this.trial.id : null,
      sample: this.index,
      samples: this.sceneData ? this.sceneData.t_s.length : 0,
      framesDrawn: this.framesDrawn,
      lastFrameTriangles: info.triangles,
      lastFrameDrawCalls: info.calls,
    };
  }
}
