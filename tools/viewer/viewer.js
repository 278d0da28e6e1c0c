// Plays the animated glTF files that rigid's examples write with --gltf (include/rigid/io/
// gltf_writer.hpp): one node per body under a z-up root, translation and rotation keyframes at
// the simulated times, fixed bodies without animation.
//
// URL parameters: gltf=URL (a .glb to load), t=SECONDS (start there), paused=1 (do not play).
// window.rigidViewer is the page's interface for tests: ready, errors, duration, setTime(t),
// bodyScreenBoxes().
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const view = document.getElementById('view');
const status = document.getElementById('status');
const playButton = document.getElementById('play');
const slider = document.getElementById('time');
const clock = document.getElementById('clock');
const filePicker = document.getElementById('file');

const api = { ready: false, errors: [], duration: 0, time: 0, playing: false, file: null };
window.rigidViewer = api;

function report(message) {
  api.errors.push(String(message));
  status.textContent = String(message);
  status.classList.add('error');
  console.error(message);
}
window.addEventListener('error', (e) => report(e.message));
window.addEventListener('unhandledrejection', (e) => report(e.reason?.message ?? e.reason));

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdde3ea);
scene.add(new THREE.HemisphereLight(0xffffff, 0x505860, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(4, 10, 6);  // three.js is y-up, like glTF
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);

let content = null;     // the loaded glTF scene
let tracks = [];        // { interpolant, binding } per animation track
let lastFrame = null;   // performance.now() of the previous animation frame while playing

function render() {
  renderer.render(scene, camera);
}

function resize() {
  const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  render();
}
new ResizeObserver(resize).observe(view);

// Poses every animated node at time t (clamped to the recording) by evaluating its tracks:
// the same interpolants an AnimationMixer uses (linear positions, slerped rotations), without
// the mixer's looping rules, so the last keyframe is reachable exactly.
function setTime(t) {
  api.time = Math.min(Math.max(Number(t) || 0, 0), api.duration);
  for (const { interpolant, binding } of tracks) binding.setValue(interpolant.evaluate(api.time), 0);
  content?.updateMatrixWorld(true);
  slider.value = String(api.time);
  clock.textContent = `t = ${api.time.toFixed(3)} s / ${api.duration.toFixed(3)} s`;
  render();
}
api.setTime = setTime;

function setPlaying(playing) {
  api.playing = playing && api.duration > 0;
  playButton.textContent = api.playing ? 'Pause' : 'Play';
  lastFrame = null;
  if (api.playing) requestAnimationFrame(tick);
}

function tick(now) {
  if (!api.playing) return;
  if (lastFrame !== null) {
    let t = api.time + (now - lastFrame) / 1000;
    if (t > api.duration) t = 0;  // loop
    setTime(t);
  }
  lastFrame = now;
  requestAnimationFrame(tick);
}

const movingBodies = () => (content ? content.getObjectsByProperty('isMesh', true) : [])
  .filter((o) => bodyNode(o)?.userData.rigid_body_type !== 'fixed');

function bodyNode(object) {
  for (let o = object; o; o = o.parent) if (o.userData && 'rigid_body_id' in o.userData) return o;
  return null;
}

// The camera looks at everything that moves over the whole recording (fixed bodies only if
// nothing moves: a ground square is sized to hold the motion and would dwarf it), from the
// front (world -y), to the right and above.
function frameCamera() {
  const box = new THREE.Box3();
  const samples = api.duration > 0 ? 24 : 0;
  let objects = movingBodies();
  if (objects.length === 0) objects = content.getObjectsByProperty('isMesh', true);
  for (let k = 0; k <= samples; ++k) {
    if (samples > 0) setTime((api.duration * k) / samples);
    for (const o of objects) box.expandByObject(o);
  }
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(1, box.getSize(new THREE.Vector3()).length() / 2);
  const distance = (1.2 * radius) / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.position.copy(centre).addScaledVector(new THREE.Vector3(0.45, 0.45, 1).normalize(), distance);
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

// Grid lines on a half-space's square (the writer marks its node rigid_half_space), so that
// heights and motion over the ground can be judged: a line every power of ten metres that
// gives at least 8 cells.
function addGrid(mesh) {
  const p = mesh.geometry.getAttribute('position');
  if (!p || p.count !== 4) return;
  const corner = (i) => new THREE.Vector3().fromBufferAttribute(p, i);
  const [c0, c1, , c3] = [0, 1, 2, 3].map(corner);
  const u = c1.clone().sub(c0), v = c3.clone().sub(c0);
  const size = u.length();
  const cells = Math.round(size / 10 ** Math.floor(Math.log10(size / 8)));
  const lift = u.clone().cross(v).normalize().multiplyScalar(size * 1e-4);
  const points = [];
  for (let i = 0; i <= cells; ++i) {
    const s = i / cells;
    points.push(c0.clone().addScaledVector(u, s), c0.clone().addScaledVector(u, s).add(v));
    points.push(c0.clone().addScaledVector(v, s), c0.clone().addScaledVector(v, s).add(u));
  }
  for (const q of points) q.add(lift);
  const lines = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(points),
                                       new THREE.LineBasicMaterial({ color: 0x7a828c }));
  mesh.add(lines);
}

function show(gltf, name) {
  if (content) scene.remove(content);
  content = gltf.scene;
  scene.add(content);
  content.traverse((o) => { if (o.isMesh && bodyNode(o)?.userData.rigid_half_space) addGrid(o); });
  const clip = gltf.animations.find((a) => a.name === 'simulation') ?? gltf.animations[0];
  tracks = clip ? clip.tracks.map((track) => ({
    interpolant: track.createInterpolant(),
    binding: new THREE.PropertyBinding(content, track.name),
  })) : [];
  api.duration = clip ? Math.max(...clip.tracks.map((t) => t.times[t.times.length - 1])) : 0;
  api.file = name;
  slider.max = String(api.duration);
  slider.step = String(api.duration > 0 ? api.duration / 2000 : 1);
  slider.disabled = playButton.disabled = api.duration === 0;
  const bodies = [];
  content.traverse((o) => { if ('rigid_body_id' in o.userData) bodies.push(o); });
  status.classList.remove('error');
  status.textContent = `${name}: ${bodies.length} bodies, ${api.duration.toFixed(3)} s` +
    (api.duration === 0 ? ' (static)' : '');
  frameCamera();
  const params = new URLSearchParams(location.search);
  setTime(params.has('t') ? Number(params.get('t')) : 0);
  api.ready = true;
  setPlaying(api.duration > 0 && params.get('paused') !== '1');
}

// Screen rectangles (CSS pixels, canvas coordinates) of the moving bodies' world bounding
// boxes at the current time, for tests that compare pictures where bodies are.
api.bodyScreenBoxes = () => {
  const rect = renderer.domElement.getBoundingClientRect();
  return movingBodies().map((o) => {
    const b = new THREE.Box3().setFromObject(o);
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < 8; ++i) {
      const p = new THREE.Vector3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z)
        .project(camera);
      const x = ((p.x + 1) / 2) * rect.width, y = ((1 - p.y) / 2) * rect.height;
      x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
    }
    return { name: bodyNode(o)?.name ?? o.name, x0, y0, x1, y1 };
  });
};

const loader = new GLTFLoader();

function loadUrl(url) {
  status.textContent = `loading ${url} ...`;
  loader.load(url, (gltf) => show(gltf, url.split('/').pop()), undefined,
    (err) => report(`cannot load ${url}: ${err.message ?? err}`));
}

filePicker.addEventListener('change', async () => {
  const file = filePicker.files[0];
  if (!file) return;
  try {
    const data = await file.arrayBuffer();
    loader.parse(data, '', (gltf) => show(gltf, file.name), (err) => report(`cannot read ${file.name}: ${err.message ?? err}`));
  } catch (err) {
    report(`cannot read ${file.name}: ${err.message ?? err}`);
  }
});
playButton.addEventListener('click', () => setPlaying(!api.playing));
slider.addEventListener('input', () => { setPlaying(false); setTime(Number(slider.value)); });
window.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); setPlaying(!api.playing); }
});

resize();
const initial = new URLSearchParams(location.search).get('gltf');
if (initial) loadUrl(initial);
