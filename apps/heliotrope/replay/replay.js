// heliotrope's replay of one run: the scene (three.js), the time controls and the synced
// plots, from the run's data inlined in the page (docs/report.md, "The replay").
'use strict';
(function() {
const data = JSON.parse(document.getElementById('data').textContent);
const plots = data.plots, frames = data.frames, geometry = data.geometry;
const frameCount = frames.row.length;
const frameTime = frames.row.map((row) => plots.t[row]);
const SKY = 3.4;  // [scene units] where the Sun, the target and the discs are drawn

// --- The scene --------------------------------------------------------------------------
const view = document.getElementById('view');
let renderer, webgl = true;
try {
  renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
} catch (error) {
  // Without WebGL the scene is not drawn; the status line, the plots and the time controls
  // still work.
  webgl = false;
  renderer = {
    domElement: document.createElement('canvas'),
    setPixelRatio() {},
    setClearColor() {},
    setSize() {},
    render() {},
  };
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0x10141c);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
camera.up.set(0, 0, -1);  // −Z, the target, up on the screen
camera.position.set(7.6, -6.2, -3.6);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, -0.8);
controls.update();
scene.add(new THREE.AmbientLight(0xffffff, 0.45));
const sunLight = new THREE.DirectionalLight(0xfff4d6, 0.9);
scene.add(sunLight);

const v3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);
// A line from a to b.
const line = (a, b, color, dashed) => {
  const g = new THREE.Geometry();
  g.vertices.push(a.clone(), b.clone());
  const material = dashed ?
      new THREE.LineDashedMaterial({color: color, dashSize: 0.15, gapSize: 0.1}) :
      new THREE.LineBasicMaterial({color: color});
  const l = new THREE.Line(g, material);
  if (dashed) l.computeLineDistances();
  return l;
};

// The body: everything fixed in B (a box, its axes, the sensor, the thrusters, the target).
const body = new THREE.Group();
scene.add(body);
const half = v3(geometry.half_size);
const box = new THREE.Mesh(
    new THREE.BoxGeometry(2 * half.x, 2 * half.y, 2 * half.z),
    new THREE.MeshLambertMaterial(
        {color: 0x8fa3bf, transparent: true, opacity: 0.35, depthWrite: false}));
body.add(box);
body.add(new THREE.LineSegments(
    new THREE.EdgesGeometry(box.geometry), new THREE.LineBasicMaterial({color: 0xb8c7dc})));
const axisLength = 1.9;
[[1, 0, 0, 0xff5555], [0, 1, 0, 0x55dd55], [0, 0, 1, 0x5599ff]].forEach((a) => {
  body.add(new THREE.ArrowHelper(
      new THREE.Vector3(a[0], a[1], a[2]), new THREE.Vector3(), axisLength, a[3], 0.18, 0.09));
});
const target = v3(geometry.target).normalize();
body.add(line(new THREE.Vector3(), target.clone().multiplyScalar(SKY), 0x5fd35f, true));
const targetMarker = new THREE.Mesh(
    new THREE.RingGeometry(0.16, 0.24, 40),
    new THREE.MeshBasicMaterial({color: 0x5fd35f, side: THREE.DoubleSide}));
targetMarker.position.copy(target.clone().multiplyScalar(SKY));
targetMarker.lookAt(new THREE.Vector3());
body.add(targetMarker);

// The sensor: four faces, shaded by their cells' currents: dark without current, from blue
// to pale yellow as the current grows to I_max (on a square-root scale, so that a weakly
// lit cell shows).
const faceColorDark = new THREE.Color(0x141c30), faceColorDim = new THREE.Color(0x3a5fb0),
      faceColorLit = new THREE.Color(0xfff0a0);
const faces = geometry.sensor.faces.map((f) => {
  const g = new THREE.Geometry();
  g.vertices.push(v3(f[0]), v3(f[1]), v3(f[2]));
  g.faces.push(new THREE.Face3(0, 1, 2));
  g.computeFaceNormals();
  const mesh = new THREE.Mesh(
      g, new THREE.MeshBasicMaterial({color: faceColorDark.clone(), side: THREE.DoubleSide}));
  body.add(mesh);
  body.add(new THREE.LineSegments(
      new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({color: 0x0a0f18})));
  return mesh;
});

// The thrusters: a nozzle each, and a plume (along −force) drawn while it fires.
const plumes = geometry.thrusters.map((t) => {
  const at = v3(t[0]), force = v3(t[1]).normalize();
  const nozzle = new THREE.Mesh(
      new THREE.ConeGeometry(0.06, 0.14, 12), new THREE.MeshLambertMaterial({color: 0x6b7480}));
  const turn = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), force);
  nozzle.quaternion.copy(turn);
  nozzle.position.copy(at);
  body.add(nozzle);
  const plume = new THREE.Mesh(
      new THREE.ConeGeometry(0.1, 0.55, 16),
      new THREE.MeshBasicMaterial({color: 0xff6a2a, transparent: true, opacity: 0.9}));
  plume.quaternion.copy(turn);  // the cone's apex toward +force: its base trails behind
  plume.position.copy(at.clone().sub(force.clone().multiplyScalar(0.3)));
  plume.visible = false;
  body.add(plume);
  return plume;
});

// The Sun (dimmed by the shadow), its ray, and the discs of the Moon and the Earth.
const sun = new THREE.Mesh(
    new THREE.SphereGeometry(0.26, 24, 16), new THREE.MeshBasicMaterial({color: 0xffd23c}));
scene.add(sun);
const sunRayGeometry = new THREE.Geometry();
sunRayGeometry.vertices.push(new THREE.Vector3(), new THREE.Vector3());
const sunRay = new THREE.Line(sunRayGeometry, new THREE.LineBasicMaterial({color: 0xffd23c}));
scene.add(sunRay);
const disc = (color) => {
  const group = new THREE.Group();
  const fill = new THREE.Mesh(new THREE.CircleGeometry(1, 64), new THREE.MeshBasicMaterial({
    color: color,
    transparent: true,
    opacity: 0.3,
    depthWrite: false,
    side: THREE.DoubleSide
  }));
  const rim = new THREE.Mesh(
      new THREE.RingGeometry(0.97, 1, 64),
      new THREE.MeshBasicMaterial({color: color, side: THREE.DoubleSide}));
  group.add(fill, rim);
  group.visible = false;
  scene.add(group);
  return group;
};
const moonDisc = disc(0x8a8f98), earthDisc = disc(0x4a7fd0);

// --- The state at a frame ---------------------------------------------------------------
let frame = 0, inertial = false;
const qNB = new THREE.Quaternion();
const sunDim = new THREE.Color(0x3a3320), sunBright = new THREE.Color(0xffd23c);
// A direction in B as the scene draws it: in B, or turned into N by q_NB.
const toScene = (b) => (inertial ? b.clone().applyQuaternion(qNB) : b.clone());
const placeDisc = (group, list, j) => {
  if (!list) return;
  const radius = list[4 * j + 3];
  group.visible = radius > 0;
  if (!group.visible) return;
  const angle = radius * Math.PI / 180;
  const direction =
      toScene(new THREE.Vector3(list[4 * j], list[4 * j + 1], list[4 * j + 2])).normalize();
  group.position.copy(direction.multiplyScalar(SKY * Math.cos(angle)));
  group.scale.setScalar(SKY * Math.sin(angle));
  group.lookAt(new THREE.Vector3());
};
const hud = document.getElementById('hud');
let hudText = '';
const percent = (x) => (100 * x).toFixed(x > 0 && x < 0.995 ? 1 : 0) + ' %';

function show(j) {
  frame = Math.max(0, Math.min(frameCount - 1, j));
  const q = frames.q.slice(4 * frame, 4 * frame + 4);
  qNB.set(q[1], q[2], q[3], q[0]).normalize();
  body.quaternion.copy(inertial ? qNB : new THREE.Quaternion());
  const sunB =
      new THREE.Vector3(frames.sun[3 * frame], frames.sun[3 * frame + 1], frames.sun[3 * frame + 2])
          .normalize();
  const sunAt = toScene(sunB).multiplyScalar(SKY);
  sun.position.copy(sunAt);
  sunRay.geometry.vertices[1].copy(sunAt);
  sunRay.geometry.verticesNeedUpdate = true;
  const fraction = frames.fraction[frame];
  sun.material.color.copy(sunDim).lerp(sunBright, fraction);
  sunLight.position.copy(sunAt);
  sunLight.intensity = 0.9 * fraction;
  for (let k = 0; k < 4; ++k) {
    const current = Math.max(0, Math.min(1, frames.i[4 * frame + k]));
    if (current > 0) {
      faces[k].material.color.copy(faceColorDim).lerp(faceColorLit, Math.sqrt(current));
    } else {
      faces[k].material.color.copy(faceColorDark);
    }
  }
  const firing = frames.thrusters[frame];
  const fired = [];
  plumes.forEach((plume, k) => {
    plume.visible = ((firing >>> k) & 1) === 1;
    if (plume.visible) fired.push(k + 1);
  });
  placeDisc(moonDisc, frames.moon, frame);
  placeDisc(earthDisc, frames.earth, frame);
  const row = frames.row[frame];
  const estimate = plots.alpha_est_deg[row];
  const shadow = fraction >= 1 ? 'in sunlight' :
      fraction <= 0            ? 'in eclipse (umbra)' :
                                 'in eclipse: ' + percent(fraction) + ' of the disc';
  const fdir = data.fdir_states[frames.fdir[frame]];
  // Text, never markup: the trace's words are shown as they are.
  const lines = [
    't = ' + plots.t[row].toFixed(1) + ' s · ' + data.modes[frames.mode[frame]],
    'α true ' + plots.alpha_true_deg[row].toFixed(2) + '°, estimated ' +
        (estimate === null ? '—' : estimate.toFixed(2) + '°') + ' · cells lit ' +
        frames.lit[frame] + ' · Sun ' + shadow,
    'ω ' + [0, 1, 2].map((a) => plots.w_deg_s[a][row].toFixed(3)).join(', ') + ' °/s · fuel ' +
        (1000 * plots.fuel_kg[row]).toFixed(2) + ' g · firing ' +
        (fired.length ? fired.join(', ') : 'none') + (fdir !== 'ok' ? ' · FDIR ' + fdir : ''),
    'view: ' + (inertial ? 'inertial frame N' : 'body axes B fixed on screen'),
  ];
  if (!webgl) lines.push('This browser gives no WebGL context: the 3-D scene is not drawn.');
  hud.replaceChildren(...lines.map((text, k) => {
    const line = document.createElement('div');
    if (k === 0) line.className = 'big';
    line.textContent = text;
    return line;
  }));
  hudText = lines.join('\n');
  slider.value = String(frame);
  drawPlots(plots.t[row]);
}

// --- The plots, in time with the scene --------------------------------------------------
const plotSpecs = [
  {
    id: 'plot_alpha',
    title: 'α [deg]: true, estimated',
    series: [[plots.alpha_true_deg, '#ffd23c', 3], [plots.alpha_est_deg, '#4fd1e8']]
  },
  {
    id: 'plot_rate',
    title: 'ω [deg/s]: x, y, z',
    series: [
      [plots.w_deg_s[0], '#ff5555'], [plots.w_deg_s[1], '#55dd55'], [plots.w_deg_s[2], '#5599ff']
    ]
  },
  {
    id: 'plot_fuel',
    title: 'fuel used [g]',
    series: [[plots.fuel_kg.map((x) => 1000 * x), '#e0e0e0']]
  },
];
const tFirst = plots.t[0], tLast = plots.t[plots.t.length - 1];
const span = Math.max(tLast - tFirst, 1e-9);
const margin = {
  left: 44,
  right: 8,
  top: 16,
  bottom: 16
};
plotSpecs.forEach((p) => {
  p.canvas = document.getElementById(p.id);
  let lo = Infinity, hi = -Infinity;
  p.series.forEach(([values]) => values.forEach((v) => {
    if (v !== null) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }));
  if (!(hi > lo)) {
    lo = (isFinite(lo) ? lo : 0) - 1;
    hi = lo + 2;
  }
  const pad = 0.05 * (hi - lo);
  p.lo = lo >= 0 ? Math.max(0, lo - pad) : lo - pad;
  p.hi = hi + pad;
});
function drawBase(p) {
  const ratio = window.devicePixelRatio || 1;
  const w = p.canvas.clientWidth, h = p.canvas.clientHeight;
  p.canvas.width = Math.round(w * ratio);
  p.canvas.height = Math.round(h * ratio);
  const base = document.createElement('canvas');
  base.width = p.canvas.width;
  base.height = p.canvas.height;
  const c = base.getContext('2d');
  c.scale(ratio, ratio);
  const x = (t) => margin.left + (w - margin.left - margin.right) * (t - tFirst) / span;
  const y = (v) => margin.top + (h - margin.top - margin.bottom) * (p.hi - v) / (p.hi - p.lo);
  c.fillStyle = '#9fb0c3';
  c.font = '11px system-ui, sans-serif';
  c.fillText(p.title, margin.left, 11);
  c.fillText(p.hi.toPrecision(3), 2, margin.top + 8);
  c.fillText(p.lo.toPrecision(3), 2, h - margin.bottom);
  c.fillText(tFirst.toFixed(0) + ' s', margin.left, h - 3);
  c.textAlign = 'right';
  c.fillText(tLast.toFixed(0) + ' s', w - margin.right, h - 3);
  c.strokeStyle = '#2e3848';
  c.strokeRect(
      margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
  p.series.forEach(([values, color, width]) => {
    c.strokeStyle = color;
    c.lineWidth = width || 1.2;
    c.beginPath();
    let drawing = false;
    values.forEach((v, k) => {
      if (v === null) {
        drawing = false;
        return;
      }
      if (drawing)
        c.lineTo(x(plots.t[k]), y(v));
      else
        c.moveTo(x(plots.t[k]), y(v));
      drawing = true;
    });
    c.stroke();
  });
  p.base = base;
  p.x = x;
  p.ratio = ratio;
  p.h = h;
}
function drawPlots(t) {
  plotSpecs.forEach((p) => {
    if (!p.base || p.canvas.clientWidth * (window.devicePixelRatio || 1) !== p.canvas.width) {
      drawBase(p);
    }
    const c = p.canvas.getContext('2d');
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.clearRect(0, 0, p.canvas.width, p.canvas.height);
    c.drawImage(p.base, 0, 0);
    c.scale(p.ratio, p.ratio);
    c.strokeStyle = '#ffffff';
    c.lineWidth = 1;
    c.beginPath();
    c.moveTo(p.x(t), margin.top);
    c.lineTo(p.x(t), p.h - margin.bottom);
    c.stroke();
  });
}
// A click on a plot moves to that time.
plotSpecs.forEach((p) => p.canvas.addEventListener('click', (e) => {
  const w = p.canvas.clientWidth;
  const t = tFirst + span * (e.offsetX - margin.left) / (w - margin.left - margin.right);
  playing = false;
  updatePlay();
  show(nearestFrame(t));
  render();
}));

// --- Time -------------------------------------------------------------------------------
const slider = document.getElementById('slider');
slider.max = String(frameCount - 1);
const playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
const frameButton = document.getElementById('frame');
document.getElementById('command').textContent = data.command;
let playing = false, simTime = frameTime[0], lastClock = null;
// The last frame at or before t.
function frameAt(t) {
  let lo = 0, hi = frameCount - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frameTime[mid] <= t)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}
// The frame nearest to t.
function nearestFrame(t) {
  const j = frameAt(t);
  return j + 1 < frameCount && frameTime[j + 1] - t < t - frameTime[j] ? j + 1 : j;
}
function updatePlay() {
  playButton.textContent = playing ? 'Pause' : 'Play';
}
slider.addEventListener('input', () => {
  show(Number(slider.value));
  simTime = frameTime[frame];
  render();
});
playButton.addEventListener('click', () => {
  if (!playing && frame === frameCount - 1) {
    simTime = frameTime[0];
    show(0);
  }
  playing = !playing;
  lastClock = null;
  updatePlay();
});
function toggleFrame() {
  inertial = !inertial;
  frameButton.textContent = 'View: ' + (inertial ? 'inertial' : 'body');
  show(frame);
  render();
}
frameButton.addEventListener('click', toggleFrame);
window.addEventListener('keydown', (e) => {
  if (e.key === ' ') {
    e.preventDefault();
    playButton.click();
  }
  if (e.key === 'v') toggleFrame();
});

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => {
  resize();
  show(frame);
  render();
});
function render() {
  renderer.render(scene, camera);
}
function loop(clock) {
  if (playing) {
    if (lastClock !== null) simTime += (clock - lastClock) / 1000 * Number(speedSelect.value);
    lastClock = clock;
    if (simTime >= frameTime[frameCount - 1]) {
      simTime = frameTime[frameCount - 1];
      playing = false;
      updatePlay();
    }
    show(frameAt(simTime));
  }
  controls.update();
  render();
  requestAnimationFrame(loop);
}
resize();
// replay.html#t=60 opens at t = 60 s (and #t=60&view=inertial in the inertial frame).
const asked = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
if (/(?:^#|&)view=inertial\b/.test(window.location.hash)) toggleFrame();
show(asked && isFinite(Number(asked[1])) ? nearestFrame(Number(asked[1])) : 0);
simTime = frameTime[frame];
render();
requestAnimationFrame(loop);

// --- The self-test (the page opened as replay.html#selftest) ----------------------------
// Moves the slider to the end as a user would and writes what the page shows, as JSON, into
// <pre id="selftest">: where the Sun and the target markers land on the screen, the angle
// between them, and how much of the canvas is drawn.
function measure() {
  render();
  const w = renderer.domElement.clientWidth, h = renderer.domElement.clientHeight;
  const pixel = (object) => {
    const p = new THREE.Vector3();
    object.getWorldPosition(p);
    p.project(camera);
    return [(p.x + 1) / 2 * w, (1 - p.y) / 2 * h];
  };
  const s = pixel(sun), t = pixel(targetMarker);
  const sunAt = new THREE.Vector3(), targetAt = new THREE.Vector3(), centre = new THREE.Vector3();
  sun.getWorldPosition(sunAt);
  targetMarker.getWorldPosition(targetAt);
  body.getWorldPosition(centre);
  const angle = sunAt.sub(centre).angleTo(targetAt.sub(centre)) * 180 / Math.PI;
  return {
    t_s: plots.t[frames.row[frame]],
    frame: frame,
    sun_px: s,
    target_px: t,
    sun_target_px: Math.hypot(s[0] - t[0], s[1] - t[1]),
    sun_target_deg: angle,
    moon_visible: moonDisc.visible,
    earth_visible: earthDisc.visible,
    hud: hudText
  };
}
function drawnPixels() {
  const c = document.createElement('canvas');
  c.width = renderer.domElement.width;
  c.height = renderer.domElement.height;
  const g = c.getContext('2d');
  g.drawImage(renderer.domElement, 0, 0);
  const pixels = g.getImageData(0, 0, c.width, c.height).data;
  let drawn = 0;
  for (let k = 0; k < pixels.length; k += 4) {
    if (Math.abs(pixels[k] - 0x10) + Math.abs(pixels[k + 1] - 0x14) +
            Math.abs(pixels[k + 2] - 0x1c) >
        24)
      ++drawn;
  }
  return drawn / (pixels.length / 4);
}
if (window.location.hash === '#selftest') {
  const result = {three: THREE.REVISION, webgl: webgl, frames: frameCount, rows: plots.t.length};
  slider.value = '0';
  slider.dispatchEvent(new Event('input'));
  result.start = measure();
  slider.value = slider.max;
  slider.dispatchEvent(new Event('input'));
  result.end = measure();
  result.drawn_fraction = drawnPixels();
  toggleFrame();
  result.end_inertial = measure();
  toggleFrame();
  result.errors = window.replayProblems.errors;
  result.warnings = window.replayProblems.warnings;
  document.getElementById('selftest').textContent = JSON.stringify(result);
  // Also on the console, for a browser that cannot print the page's document (Firefox).
  console.log('heliotrope-selftest ' + encodeURIComponent(JSON.stringify(result)));
}
})();
