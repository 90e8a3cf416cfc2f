// The scene the arm plans in, on the HMI page (docs/hmi.md): a 3D view
// (three.js from Debian's libjs-three, no build step) of the glTF the
// exports write, the same shapes drawn on the camera image, a table for
// keyboard and screen-reader users, and one-switch selection: the page
// steps through the objects at the user's pace, highlighted in both views,
// and a single key (Space) selects the highlighted one. Runs after hmi.js,
// whose helpers ($, api, svgElement, clearLayer, showError) it uses.
"use strict";

const SCENE_COLOURS = { object: 0xd96c00, highlighted: 0xffd000, selected: 0x1e7be0, part: 0x8a8f99 };
const SWITCH_KEY = " ";

const sceneState = {
  data: null,            // /api/scene.json's answer
  selected: null,        // the selected object's id
  highlighted: null,     // the id one-switch stepping shows
  view: null,            // the 3D view, when WebGL and three.js are there
  loads: 0,              // answers of older requests are dropped
  scan: { on: false, pace: 2500, index: -1, timer: null, presses: [] },
};
window.hmiScene = sceneState;  // the browser test reads it

const objectsOfScene = () => (sceneState.data ? sceneState.data.objects : []);
const objectById = (id) => objectsOfScene().find((o) => o.id === id);

// ---- words for one object --------------------------------------------------------

const cm = (m) => (100 * m).toFixed(1);
const mm = (m) => (1000 * m).toFixed(1);
const triple = (v) => `(${v.map(cm).join(", ")}) cm`;
function describeSize(o) { return o.dimensions.map((d) => `${d.name} ${cm(d.m)} cm`).join(", "); }
function describeSigma(o) {
  const sizes = o.dimensions.map((d) => `${d.name} ±${mm(d.sigma_m)} mm`).join(", ");
  return `${sizes}; position ±(${o.origin_sigma_m.map(mm).join(", ")}) mm; axis ±${o.axis_sigma_deg.toFixed(1)}°`;
}
function describeAge(seconds) { return `${Math.round(seconds)} s ago`; }

// ---- the 3D view -------------------------------------------------------------------------

/// The robot's base frame (x forward, y left, z up) in three.js's y-up
/// world, as the glTF export's root node turns it.
const toThree = ([x, y, z]) => new THREE.Vector3(-y, z, -x);

class SceneView {
  constructor(box) {
    this.box = box;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setClearColor(0xf4f4f4);
    this.renderer.domElement.id = "scene-canvas";
    box.appendChild(this.renderer.domElement);
    this.camera = new THREE.PerspectiveCamera(45, 4 / 3, 0.02, 20);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 0.5);
    sun.position.set(0.3, 1, 0.6);
    this.scene.add(sun);
    this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableKeys = false;  // the view's own keys (turn, zoom) are below; arrows elsewhere move the image's cursor
    this.controls.addEventListener("change", () => this.render());
    // OrbitControls makes the canvas a tab stop; the view around it is the one.
    this.renderer.domElement.tabIndex = -1;
    this.objects = {};  // id -> its meshes
    this.content = null;
    this.home = null;
  }

  /// The scene read from `glb` (the export, read by three.js's GLTFLoader),
  /// seen from `camera` (/api/scene.json's image camera) or from the robot.
  show(glb, camera) {
    return new Promise((resolve, reject) => {
      new THREE.GLTFLoader().parse(glb, "", (gltf) => {
        if (this.content) this.scene.remove(this.content);
        this.content = gltf.scene;
        this.objects = {};
        gltf.scene.traverse((node) => this.paint(node));
        this.scene.add(gltf.scene);
        this.place(camera);
        resolve();
      }, (error) => reject(new Error(`three.js cannot read the scene's glTF: ${error}`)));
    });
  }

  paint(node) {
    const kind = node.userData && node.userData.kind;
    if (kind !== "object" && kind !== "container part") return;
    const meshes = [];
    node.traverse((m) => { if (m.isMesh) meshes.push(m); });
    for (const m of meshes)
      m.material = kind === "object"
        ? new THREE.MeshLambertMaterial({ color: SCENE_COLOURS.object })
        : new THREE.MeshLambertMaterial({ color: SCENE_COLOURS.part, transparent: true, opacity: 0.3, depthWrite: false });
    if (kind === "object") {
      this.objects[node.name] = meshes;
      for (const m of meshes) m.userData.objectId = node.name;
    }
  }

  /// Starts from the camera's own view, so that the 3D view and the image
  /// agree; the person turns it from there.
  place(camera) {
    const width = this.box.clientWidth || 640;
    const aspect = camera ? camera.width / camera.height : 4 / 3;
    this.renderer.setSize(width, Math.round(width / aspect));
    this.camera.aspect = aspect;
    const eye = camera ? camera.position_m : [0, 0, 1.2];
    const forward = camera ? camera.forward : [1, 0, -0.3];
    this.camera.fov = camera ? camera.vertical_fov_deg : 50;
    this.camera.position.copy(toThree(eye));
    const objects = objectsOfScene();
    const depth = objects.length ? Math.max(0.3, ...objects.map((o) =>
      o.centre_m.reduce((s, v, k) => s + (v - eye[k]) * forward[k], 0))) : 1.0;
    const target = toThree(eye.map((v, k) => v + forward[k] * depth));
    this.camera.up.set(0, 1, 0);
    this.camera.lookAt(target);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(target);
    this.controls.update();
    this.home = { position: this.camera.position.clone(), target: target.clone() };
    this.render();
  }

  render() { this.renderer.render(this.scene, this.camera); }

  colour(id, colour) {
    for (const m of this.objects[id] || []) m.material.color.setHex(colour);
  }

  /// Colours every object by its state: selected, highlighted or plain.
  recolour() {
    for (const id of Object.keys(this.objects))
      this.colour(id, id === sceneState.selected ? SCENE_COLOURS.selected
                    : id === sceneState.highlighted ? SCENE_COLOURS.highlighted : SCENE_COLOURS.object);
    this.render();
  }

  /// The object under a canvas pixel, or null.
  pick(event) {
    const canvas = this.renderer.domElement, box = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((event.clientX - box.left) / box.width) * 2 - 1,
                                  -((event.clientY - box.top) / box.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    const hit = ray.intersectObjects(Object.values(this.objects).flat(), false)[0];
    return hit ? hit.object.userData.objectId : null;
  }

  /// Turns the view about its target (radians) or moves towards it (factor).
  orbit(azimuth, elevation, factor = 1) {
    const offset = this.camera.position.clone().sub(this.controls.target);
    const s = new THREE.Spherical().setFromVector3(offset);
    s.theta += azimuth;
    s.phi = Math.min(Math.PI - 0.05, Math.max(0.05, s.phi + elevation));
    s.radius = Math.min(10, Math.max(0.05, s.radius * factor));
    this.camera.position.copy(this.controls.target).add(new THREE.Vector3().setFromSpherical(s));
    this.controls.update();
  }

  reset() {
    if (!this.home) return;
    this.camera.position.copy(this.home.position);
    this.controls.target.copy(this.home.target);
    this.controls.update();
  }

  /// Where a base-frame point is drawn on the canvas and the colour there
  /// (for the browser test: the pixels, not only that a canvas exists).
  pixelAt(base) {
    this.render();
    const v = toThree(base).project(this.camera);
    const canvas = this.renderer.domElement;
    const x = Math.round(((v.x + 1) / 2) * canvas.width), y = Math.round(((1 - v.y) / 2) * canvas.height);
    const gl = this.renderer.getContext(), rgba = new Uint8Array(4);
    gl.readPixels(x, canvas.height - 1 - y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    return { x, y, width: canvas.width, height: canvas.height, rgba: Array.from(rgba) };
  }
}

function makeView() {
  const status = $("scene-3d-status");
  if (typeof THREE === "undefined" || !THREE.GLTFLoader || !THREE.OrbitControls) {
    status.textContent = "No 3D view: this HMI server has no three.js (Debian's libjs-three). The table below lists the scene.";
    return null;
  }
  try {
    return new SceneView($("scene-3d"));
  } catch (e) {
    status.textContent = `No 3D view: this browser offers no WebGL (${e.message}). The table below lists the scene.`;
    return null;
  }
}

// ---- the shapes on the camera image ------------------------------------------------------

function drawOutlines() {
  const layer = clearLayer("overlay-scene");
  for (const o of objectsOfScene()) {
    if (!o.outline) continue;
    const g = svgElement("g", { class: "scene-shape", "data-id": o.id }, layer);
    for (const line of o.outline)
      svgElement("polyline", { points: line.map((p) => p.join(",")).join(" ") }, g);
  }
  markOutlines();
}

function markOutlines() {
  for (const g of document.querySelectorAll("#overlay-scene .scene-shape")) {
    g.classList.toggle("highlighted", g.dataset.id === sceneState.highlighted);
    g.classList.toggle("selected", g.dataset.id === sceneState.selected);
  }
}

// ---- the table -----------------------------------------------------------------------------

function headedTable(caption, headings) {
  const table = document.createElement("table");
  table.createCaption().textContent = caption;
  const head = table.createTHead().insertRow();
  for (const h of headings) {
    const th = document.createElement("th");
    th.scope = "col";
    th.textContent = h;
    head.appendChild(th);
  }
  return table;
}

function fillTables() {
  const box = $("scene-table-box");
  box.replaceChildren();
  const { objects, containers, frame } = sceneState.data;
  const table = headedTable(
    objects.length ? `The objects, in the robot's frame "${frame}" (x forward, y left, z up)`
                   : "No objects in the scene yet: run a task first",
    ["Object", "Class", "Where", "Size", "Uncertainty (1-sigma)", "Seen", "Select"]);
  table.id = "scene-table";
  const body = table.createTBody();
  for (const o of objects) {
    const row = body.insertRow();
    row.dataset.id = o.id;
    for (const text of [o.id, `${o.class} (${o.shape})`, triple(o.centre_m), describeSize(o), describeSigma(o),
                        describeAge(o.age_s)])
      row.insertCell().textContent = text;
    const button = document.createElement("button");
    button.type = "button";
    button.textContent = "Select";
    button.setAttribute("aria-label", `Select ${o.id}`);
    button.addEventListener("click", () => selectObject(o.id));
    row.insertCell().appendChild(button);
  }
  box.appendChild(table);
  const walls = headedTable("The containers, as obstacles", ["Container", "Parts", "Seen"]);
  const wallBody = walls.createTBody();
  for (const c of containers) {
    const row = wallBody.insertRow();
    row.insertCell().textContent = c.name;
    row.insertCell().textContent = c.parts.map((p) => p.name).join(", ");
    row.insertCell().textContent = describeAge(c.age_s);
  }
  box.appendChild(walls);
  markRows();
}

function markRows() {
  for (const row of document.querySelectorAll("#scene-table tbody tr")) {
    row.classList.toggle("highlighted", row.dataset.id === sceneState.highlighted);
    if (row.dataset.id === sceneState.selected) row.setAttribute("aria-current", "true");
    else row.removeAttribute("aria-current");
  }
}

// ---- highlight and selection, in every view ---------------------------------------------------

function showMarks() {
  markOutlines();
  markRows();
  if (sceneState.view) sceneState.view.recolour();
  document.body.dataset.highlighted = sceneState.highlighted || "";
  document.body.dataset.selected = sceneState.selected || "";
}

function highlight(id) {
  sceneState.highlighted = id;
  const o = objectById(id);
  $("scan-status").textContent = o ? `${o.id}: a ${o.class}. Press Space to select it.` : "";
  showMarks();
}

function selectObject(id) {
  const o = objectById(id);
  sceneState.selected = o ? id : null;
  showMarks();
  $("scene-details").hidden = !o;
  if (!o) { $("scene-selected").textContent = "No object selected."; return; }
  $("s-id").textContent = o.id;
  $("s-class").textContent = `${o.class}, a ${o.shape}${o.container ? ` in the ${o.container}` : ""}`;
  $("s-size").textContent = describeSize(o);
  $("s-sigma").textContent = describeSigma(o);
  $("s-where").textContent = `centre ${triple(o.centre_m)}`;
  $("s-grasp").textContent = triple(o.grasp.position_m);
  $("s-age").textContent = describeAge(o.age_s);
  $("scene-selected").textContent =
    `Selected ${o.id}: a ${o.class}, ${describeSize(o)}, at ${triple(o.centre_m)} in the robot's frame, seen ${describeAge(o.age_s)}.`;
}

// ---- one switch ---------------------------------------------------------------------------------

function stopStepping() {
  clearInterval(sceneState.scan.timer);
  sceneState.scan.timer = null;
}

function step() {
  const objects = objectsOfScene();
  if (!objects.length) return;
  const scan = sceneState.scan;
  scan.index = (scan.index + 1) % objects.length;
  highlight(objects[scan.index].id);
}

function startStepping() {
  stopStepping();
  if (!objectsOfScene().length) {
    $("scan-status").textContent = "Nothing to step through: the scene has no objects yet.";
    return;
  }
  sceneState.scan.timer = setInterval(step, sceneState.scan.pace);
  document.body.dataset.scan = "stepping";
  step();
}

function setScan(on) {
  sceneState.scan.on = on;
  $("scan").checked = on;
  if (on) startStepping();
  else {
    stopStepping();
    highlight(null);
    document.body.dataset.scan = "off";
  }
}

/// The switch: while stepping it selects the highlighted object and stops;
/// stopped, it steps again. Space everywhere, except on the checkbox that
/// turns stepping off.
function onSwitch(event) {
  if (!sceneState.scan.on || event.key !== SWITCH_KEY || event.target.id === "scan") return;
  event.preventDefault();
  event.stopPropagation();
  if (event.repeat) return;
  if (!sceneState.scan.timer) { startStepping(); return; }
  const chosen = sceneState.highlighted;
  stopStepping();
  selectObject(chosen);
  sceneState.scan.presses.push({ highlighted: chosen, selected: sceneState.selected });
  document.body.dataset.scan = "selected";
  $("scan-status").textContent = `Selected ${chosen}. Press Space to step through the objects again.`;
}

function setPace(ms) {
  const select = $("scan-pace");
  if (![...select.options].some((o) => o.value === String(ms)))
    select.add(new Option(`${(ms / 1000).toFixed(1)} s`, String(ms)));
  select.value = String(ms);
  sceneState.scan.pace = ms;
  if (sceneState.scan.timer) startStepping();
}

// ---- loading --------------------------------------------------------------------------------------

async function loadScene() {
  const load = ++sceneState.loads;
  const frame = window.hmi && window.hmi.frame;
  try {
    const query = frame ? `?frame=${frame.id}` : "";
    const [data, glb] = await Promise.all([
      api(`/api/scene.json${query}`).then((r) => r.json()),
      sceneState.view ? api("/api/scene.glb").then((r) => r.arrayBuffer()) : null]);
    if (load !== sceneState.loads) return;
    sceneState.data = data;
    if (sceneState.view) {
      await sceneState.view.show(glb, data.image.camera);
      $("scene-3d-status").textContent = "";
    }
    drawOutlines();
    fillTables();
    if (!objectById(sceneState.selected)) selectObject(null);
    sceneState.scan.index = -1;
    if (sceneState.scan.on && document.body.dataset.scan !== "selected") startStepping();
    showMarks();
    document.body.dataset.scene = `${data.objects.length} objects`;
  } catch (e) {
    showError(`Cannot show the scene: ${e.message}`);
  }
}

function onSceneKey(event) {
  const view = sceneState.view;
  if (!view) return;
  const turn = Math.PI / 36;
  const moves = { ArrowLeft: [-turn, 0], ArrowRight: [turn, 0], ArrowUp: [0, -turn], ArrowDown: [0, turn] };
  if (moves[event.key]) view.orbit(...moves[event.key]);
  else if (event.key === "+" || event.key === "=") view.orbit(0, 0, 0.9);
  else if (event.key === "-") view.orbit(0, 0, 1 / 0.9);
  else if (event.key === "0") view.reset();
  else return;
  event.preventDefault();
}

function startScene() {
  sceneState.view = makeView();
  if (sceneState.view)
    sceneState.view.renderer.domElement.addEventListener("click", (e) => {
      const id = sceneState.view.pick(e);
      if (id) selectObject(id);
    });
  $("scene-3d").addEventListener("keydown", onSceneKey);
  $("scene-refresh").addEventListener("click", loadScene);
  $("scan").addEventListener("change", (e) => setScan(e.target.checked));
  $("scan-pace").addEventListener("change", (e) => setPace(Number(e.target.value)));
  window.addEventListener("keydown", onSwitch, true);  // first: the switch means select, wherever focus is
  document.addEventListener("hmi:world-changed", loadScene);
  // The outlines are of the camera of the image they were asked with: the
  // first image's (it may have come before this script ran).
  let asked = false;
  const first = () => { if (!asked) { asked = true; loadScene(); } };
  document.addEventListener("hmi:frame", first);
  if (window.hmi && window.hmi.frame) first();
  // A carer may set one-switch stepping in the address: ?scan=on&pace=1500.
  const params = new URLSearchParams(location.search);
  const pace = Number(params.get("pace"));
  if (pace >= 300 && pace <= 20000) setPace(Math.round(pace));
  if (params.get("scan") === "on") setScan(true);
}

startScene();
