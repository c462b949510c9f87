// The page script of `pileplan view` (docs/drawing.md): builds a three.js scene from the data
// that scene_viewer.cpp embeds (#pileplan-data), with orbit controls, labels, support edges, the
// cloud and a step slider through the plan. Everything it needs is in the page: no network.
//
// When the scene is built, <body> carries data-status="ready" and counts (data-objects,
// data-edges, data-steps, data-step, data-visible, data-hands, data-cloud) that tests read back
// with `chromium --dump-dom`; on failure data-status="error" and #status says why.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('pileplan-data').textContent);
const body = document.body;
const statusLine = document.getElementById('status');

function fail(message) {
  body.dataset.status = 'error';
  statusLine.textContent = message;
  statusLine.style.display = 'block';
}

// Shapes stand along the world's z, as in the scene file.
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

function vec(a) {
  return new THREE.Vector3(a[0], a[1], a[2]);
}

function geometryOf(o) {
  if (o.shape === 'box') return new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
  if (o.shape === 'cylinder') {
    // three's cylinders stand along y; the scene's along local z.
    const g = new THREE.CylinderGeometry(o.size[0], o.size[0], o.size[1], 48);
    g.rotateX(Math.PI / 2);
    return g;
  }
  return new THREE.SphereGeometry(o.size[0], 48, 24);
}

// A label: an HTML element kept over a world point (updated on every render).
const labelLayer = document.getElementById('labels');
const labels = [];
function addLabel(text, className, colour, anchor) {
  const el = document.createElement('div');
  el.className = 'label ' + className;
  el.textContent = text;
  if (colour) el.style.color = colour;
  labelLayer.appendChild(el);
  const label = { el, anchor, visible: true };
  labels.push(label);
  return label;
}

// Overlays (edges, hands) are drawn over the shapes, as in the PNG pictures, so that an edge
// inside a pile stays visible.
function overlayMaterial(colour) {
  return new THREE.MeshBasicMaterial({ color: colour, depthTest: false, depthWrite: false,
                                       transparent: true });
}

// An arrow from a to b as a solid shaft (WebGL draws lines 1 px wide) and a cone; dashed shafts
// are cut into dashes.
function arrow(a, b, colour, radius, dashed) {
  const group = new THREE.Group();
  const material = overlayMaterial(colour);
  const dir = new THREE.Vector3().subVectors(b, a);
  const length = dir.length();
  if (length <= 1e-9) return group;
  dir.normalize();
  const head = Math.min(0.4 * length, 6 * radius);
  const shaftEnd = length - head;
  const along = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
  const piece = (from, to) => {
    const g = new THREE.CylinderGeometry(radius, radius, to - from, 12);
    const m = new THREE.Mesh(g, material);
    m.quaternion.copy(along);
    m.position.copy(a).addScaledVector(dir, (from + to) / 2);
    m.renderOrder = 10;
    group.add(m);
  };
  if (dashed) {
    const dash = 4 * radius, gap = 3 * radius;
    for (let s = 0; s < shaftEnd; s += dash + gap) piece(s, Math.min(s + dash, shaftEnd));
  } else {
    piece(0, shaftEnd);
  }
  const cone = new THREE.Mesh(new THREE.ConeGeometry(2.6 * radius, head, 16), material);
  cone.quaternion.copy(along);
  cone.position.copy(a).addScaledVector(dir, length - head / 2);
  cone.renderOrder = 10;
  group.add(cone);
  return group;
}

// Where a label may sit on an object: points on its surface (found by casting rays at it from
// its bounding box's top and sides), 8 mm out, best first: on top, near the middle of a face.
function surfacePoints(mesh) {
  const geometry = mesh.geometry;
  geometry.computeBoundingBox();
  const box = geometry.boundingBox;
  const centre = box.getCenter(new THREE.Vector3());
  const half = box.getSize(new THREE.Vector3()).multiplyScalar(0.5);
  const caster = new THREE.Raycaster();
  const points = [];
  const axes = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  const sides = [[2, 1], [0, 1], [0, -1], [1, 1], [1, -1]];  // local +z, ±x, ±y (not the bottom)
  const grid = [0, -0.3, 0.3, -0.6, 0.6];
  for (const [axis, sign] of sides) {
    const t1 = axes[(axis + 1) % 3], t2 = axes[(axis + 2) % 3];
    const h1 = half.getComponent((axis + 1) % 3), h2 = half.getComponent((axis + 2) % 3);
    const out = axes[axis].clone().multiplyScalar(sign);
    for (const u of grid) {
      for (const v of grid) {
        const start = centre.clone().addScaledVector(out, half.getComponent(axis) + 0.05)
                          .addScaledVector(t1, u * h1).addScaledVector(t2, v * h2);
        const worldStart = mesh.localToWorld(start.clone());
        const worldDir = out.clone().negate().transformDirection(mesh.matrixWorld);
        caster.set(worldStart, worldDir);
        const hit = caster.intersectObject(mesh, false)[0];
        if (!hit) continue;
        const normal = hit.face.normal.clone().transformDirection(mesh.matrixWorld);
        const up = normal.z > 0.7;
        points.push({ point: hit.point.clone().addScaledVector(normal, 0.008),
                      score: (up ? 0 : 10) + u * u + v * v });
      }
    }
  }
  points.sort((a, b) => a.score - b.score);
  if (points.length === 0) points.push({ point: mesh.position.clone(), score: 0 });
  return points.map((p) => p.point);
}

function build() {
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail('this browser cannot draw WebGL: ' + e.message);
    return;
  }
  const view = document.getElementById('view');
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(view.clientWidth, view.clientHeight);
  renderer.setClearColor(new THREE.Color(data.background));
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  const cam = data.camera;
  const camera = new THREE.PerspectiveCamera(cam.fov, view.clientWidth / view.clientHeight,
                                             0.01, 100);
  camera.up.set(0, 0, 1);
  const eye = vec(cam.eye), target = vec(cam.target);
  camera.position.copy(vec(cam.eye));
  camera.lookAt(vec(cam.target));

  // Lights as in the PNG pictures: ambient, a key light from above, left and behind the eye,
  // and a light at the eye, so that top faces are brightest and no face is black. three's
  // lights are physical (a Lambert surface returns intensity / pi), hence the factors of pi.
  scene.add(new THREE.AmbientLight(0xffffff, 0.35 * Math.PI));
  const key = new THREE.DirectionalLight(0xffffff, 0.5 * Math.PI);
  const back = new THREE.Vector3().subVectors(eye, target).setZ(0);
  if (back.lengthSq() < 1e-12) back.set(-1, 0, 0);
  back.normalize();
  const left = new THREE.Vector3(0, 0, 1).cross(back).negate();  // the picture's left
  key.position.copy(target).addScaledVector(back, 0.6).addScaledVector(left, 0.8).setZ(target.z + 2);
  key.target.position.copy(target);
  scene.add(key, key.target);
  const headLight = new THREE.DirectionalLight(0xffffff, 0.35 * Math.PI);
  headLight.position.set(0, 0, 0);
  headLight.target.position.set(0, 0, -1);
  camera.add(headLight, headLight.target);
  scene.add(camera);

  const hasCloud = data.cloud && data.cloud.count > 0;
  const objects = data.objects.map((o, index) => {
    const geometry = geometryOf(o);
    const colour = new THREE.Color(o.colour);
    const material = new THREE.MeshLambertMaterial({ color: colour });
    if (hasCloud) {  // the shapes over their points: see both
      material.transparent = true;
      material.opacity = 0.55;
    }
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.copy(vec(o.position));
    mesh.quaternion.set(o.quaternion[0], o.quaternion[1], o.quaternion[2], o.quaternion[3]);
    scene.add(mesh);
    const outlineMaterial = new THREE.LineBasicMaterial({ color: colour.clone().multiplyScalar(0.55) });
    const outline = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 35), outlineMaterial);
    mesh.add(outline);
    // The object acted on gets a rim in the acting hand's colour: its back faces, grown by
    // 6 mm, behind the shape (an outline that WebGL's 1-pixel lines cannot give).
    const rim = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({
      color: data.hand_colours.acting, side: THREE.BackSide }));
    geometry.computeBoundingBox();
    const extent = new THREE.Vector3();
    geometry.boundingBox.getSize(extent);
    rim.scale.set(1 + 0.012 / extent.x, 1 + 0.012 / extent.y, 1 + 0.012 / extent.z);
    rim.visible = false;
    mesh.add(rim);
    mesh.updateMatrixWorld(true);
    const label = addLabel(o.id, o.static ? 'object static' : 'object', null, null);
    label.mesh = mesh;
    label.candidates = surfacePoints(mesh);
    label.anchor = label.candidates[0];
    return { data: o, index, mesh, material, outline, outlineMaterial, colour, label, rim };
  });

  const edgeGroup = new THREE.Group();
  scene.add(edgeGroup);
  const edges = data.edges.map((e) => {
    const a = vec(e.start), b = vec(e.end);
    const group = arrow(a, b, e.colour, 0.0028, e.label === 'uncertain');
    edgeGroup.add(group);
    let label = null;
    if (e.support_ratio !== null) {
      const mid = new THREE.Vector3().addVectors(a, b).multiplyScalar(0.5);
      label = addLabel('r_s=' + e.support_ratio.toFixed(2), 'edge', e.colour, mid);
      label.beside = true;  // right of the arrow, not over it
    }
    return { data: e, group, label };
  });

  const handGroup = new THREE.Group();
  scene.add(handGroup);
  let handLabels = [];

  let cloudPoints = null;
  if (hasCloud) {
    const decode = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const positions = new Float32Array(decode(data.cloud.positions).buffer);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    const material = new THREE.PointsMaterial({ size: 1.5, sizeAttenuation: false });
    if (data.cloud.colours) {
      const rgb = decode(data.cloud.colours);
      const colours = new Float32Array(rgb.length);
      const c = new THREE.Color();
      for (let i = 0; i < rgb.length; i += 3) {  // sRGB bytes to three's linear working space
        c.setRGB(rgb[i] / 255, rgb[i + 1] / 255, rgb[i + 2] / 255, THREE.SRGBColorSpace);
        colours[i] = c.r; colours[i + 1] = c.g; colours[i + 2] = c.b;
      }
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      material.vertexColors = true;
    } else {
      material.color = new THREE.Color(data.cloud.colour);
    }
    cloudPoints = new THREE.Points(geometry, material);
    scene.add(cloudPoints);
  }

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(target);
  controls.update();

  const toggles = {
    labels: document.getElementById('show-labels'),
    edges: document.getElementById('show-edges'),
    cloud: document.getElementById('show-cloud'),
  };
  if (!hasCloud) toggles.cloud.parentElement.style.display = 'none';
  if (data.edges.length === 0) toggles.edges.parentElement.style.display = 'none';

  // Each object's label goes to the best point of its surface that the camera sees; when none
  // is seen (the object is hidden), to its first point, dimmed. Chosen again when the view
  // settles or the step changes, not on every frame.
  const raycaster = new THREE.Raycaster();
  const meshes = objects.map((o) => o.mesh);
  function seen(point, mesh) {
    const to = point.clone().sub(camera.position);
    const distance = to.length();
    raycaster.set(camera.position, to.normalize());
    raycaster.far = distance;
    for (const hit of raycaster.intersectObjects(meshes, false))
      if (hit.object !== mesh && hit.object.visible && hit.distance < distance - 0.005) return false;
    return true;
  }
  function placeLabels() {
    for (const o of objects) {
      const l = o.label;
      if (!o.mesh.visible) continue;
      const best = l.candidates.find((p) => seen(p, o.mesh));
      l.anchor = best || l.candidates[0];
      l.el.classList.toggle('hidden', !best);
    }
  }

  const projected = new THREE.Vector3();
  function render() {
    renderer.render(scene, camera);
    const w = renderer.domElement.clientWidth, h = renderer.domElement.clientHeight;
    const showLabels = toggles.labels.checked;
    for (const l of labels) {
      projected.copy(l.anchor).project(camera);
      const onScreen = projected.z < 1 && Math.abs(projected.x) <= 1.2 && Math.abs(projected.y) <= 1.2;
      if (!l.visible || !showLabels || !onScreen) {
        l.el.style.display = 'none';
        continue;
      }
      l.el.style.display = '';
      l.el.style.transform = (l.beside ? 'translate(8px, -50%)' : 'translate(-50%, -100%)') +
          ' translate(' +
          ((projected.x + 1) / 2 * w).toFixed(1) + 'px,' + ((1 - projected.y) / 2 * h).toFixed(1) + 'px)';
    }
  }
  controls.addEventListener('change', render);
  controls.addEventListener('end', () => {
    placeLabels();
    render();
  });
  for (const t of Object.values(toggles)) t.addEventListener('change', () => show(current));

  const slider = document.getElementById('step');
  const stepTitle = document.getElementById('step-title');
  const stepCount = document.getElementById('step-count');
  const last = data.steps.length - 1;
  slider.max = String(last);
  if (last === 0) document.getElementById('stepper').style.display = 'none';

  let current = 0;
  function show(k) {
    current = k;
    const step = data.steps[k];
    const gone = new Set(step.gone), held = new Set(step.held);
    let visible = 0;
    for (const o of objects) {
      const isGone = gone.has(o.index);
      o.mesh.visible = !isGone;
      o.label.visible = !isGone;
      visible += isGone ? 0 : 1;
      const faded = held.has(o.index);
      o.material.transparent = faded || hasCloud;
      o.material.opacity = faded ? 0.3 : hasCloud ? 0.55 : 1;
      o.material.depthWrite = !faded;
      o.material.needsUpdate = true;
      const acted = o.index === step.acted;
      o.rim.visible = acted && !isGone;
      o.label.el.classList.toggle('acted', acted);
      o.label.el.style.color = acted ? data.hand_colours.acting : '';
    }
    let shownEdges = 0;
    for (const e of edges) {
      const on = toggles.edges.checked && !gone.has(e.data.from) && !gone.has(e.data.to) &&
                 !held.has(e.data.from) && !held.has(e.data.to);
      e.group.visible = on;
      if (e.label) e.label.visible = on;
      shownEdges += on ? 1 : 0;
    }
    handGroup.clear();
    for (const l of handLabels) {
      l.el.remove();
      labels.splice(labels.indexOf(l), 1);
    }
    handLabels = [];
    for (const hand of step.hands) {
      const p = vec(hand.position), approach = vec(hand.approach).normalize();
      const tail = p.clone().addScaledVector(approach, -data.hand_arrow);
      handGroup.add(arrow(tail, p, hand.colour, 0.004, false));
      const dot = new THREE.Mesh(new THREE.SphereGeometry(0.012, 24, 12), overlayMaterial(hand.colour));
      dot.position.copy(p);
      dot.renderOrder = 11;
      handGroup.add(dot);
      handLabels.push(addLabel(hand.hand + ' (' + hand.role + ')', 'hand', hand.colour, tail));
    }
    if (cloudPoints) cloudPoints.visible = toggles.cloud.checked;
    slider.value = String(k);
    stepTitle.textContent = step.title;
    stepCount.textContent = last > 0 ? k + ' / ' + last : '';
    body.dataset.step = String(k);
    body.dataset.visible = String(visible);
    body.dataset.hands = String(step.hands.length);
    body.dataset.shownEdges = String(shownEdges);
    placeLabels();
    render();
  }

  function stepFromHash() {
    const m = /(?:^#|&)step=(\d+)/.exec(window.location.hash);
    return m ? Math.min(Number(m[1]), last) : 0;
  }
  slider.addEventListener('input', () => {
    show(Number(slider.value));
    history.replaceState(null, '', '#step=' + current);
  });
  document.getElementById('prev').addEventListener('click', () => {
    if (current > 0) slider.value = String(current - 1), slider.dispatchEvent(new Event('input'));
  });
  document.getElementById('next').addEventListener('click', () => {
    if (current < last) slider.value = String(current + 1), slider.dispatchEvent(new Event('input'));
  });
  window.addEventListener('hashchange', () => show(stepFromHash()));
  window.addEventListener('resize', () => {
    camera.aspect = view.clientWidth / view.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(view.clientWidth, view.clientHeight);
    render();
  });

  show(stepFromHash());
  body.dataset.objects = String(objects.length);
  body.dataset.edges = String(edges.length);
  body.dataset.steps = String(last);
  body.dataset.cloud = String(hasCloud ? data.cloud.count : 0);
  body.dataset.status = 'ready';
}

try {
  build();
} catch (e) {
  fail('the viewer failed: ' + e.message);
}
