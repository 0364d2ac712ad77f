// The replay page's script (include/octoguard/io/replay_page.h). It reads
// the JSON in #replay-data and draws with three.js (global THREE, inlined
// before it). Keys: arrows step one cycle, space plays and pauses, 1 2 3 the
// top, front and side views (orthographic), 0 the orbit camera, o the
// octree's leaves, b the buffers. The URL's hash may set the start
// (#cycle=N&view=top&keys=ArrowRight,ArrowRight): the page's tests use it.
// window.octoguardReplay and <pre id="replay-state"> report what is shown.
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("replay-data").textContent);
  var HIGHLIGHT = 0xe0201b, DIVERGE = 0xff8c00, MOVING = 0x3b7ddd, STATIC = 0x9aa3ad, LEAF = 0x2a9d4b;
  var W = window.innerWidth - 320, H = window.innerHeight - 70;
  var renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  renderer.setSize(W, H);
  document.getElementById("view").appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, -4, 6);
  scene.add(sun);
  // The world is z up (docs/conventions.md).
  THREE.Object3D.DefaultUp.set(0, 0, 1);
  var lo = D.bounds[0], hi = D.bounds[1];
  var centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  var span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5);
  var persp = new THREE.PerspectiveCamera(40, W / H, span / 200, span * 20);
  persp.up.set(0, 0, 1);
  persp.position.set(centre.x + 1.3 * span, centre.y - 1.6 * span, centre.z + 1.0 * span);
  var ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, -span * 20, span * 20);
  var camera = persp, viewName = "orbit";
  var controls = new THREE.OrbitControls(persp, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  controls.addEventListener("change", function () { render(); });

  function setView(name) {
    viewName = name;
    if (name === "orbit") { camera = persp; controls.enabled = true; render(); return; }
    controls.enabled = false;
    var a = W / H, h = span * 0.65;
    ortho.left = -h * a; ortho.right = h * a; ortho.top = h; ortho.bottom = -h;
    var d = span * 5;
    if (name === "top") { ortho.up.set(0, 1, 0); ortho.position.set(centre.x, centre.y, centre.z + d); }
    if (name === "front") { ortho.up.set(0, 0, 1); ortho.position.set(centre.x, centre.y - d, centre.z); }
    if (name === "side") { ortho.up.set(0, 0, 1); ortho.position.set(centre.x + d, centre.y, centre.z); }
    ortho.lookAt(centre);
    ortho.updateProjectionMatrix();
    camera = ortho;
    render();
  }

  // One mesh group per primitive: its shape and, for a moving one, its buffer.
  var prims = D.primitives.map(function (p, i) {
    var mat = new THREE.MeshLambertMaterial({color: p.moving ? MOVING : STATIC});
    var g = new THREE.Group();
    var body = shapeGroup(p, p.radius, mat);
    g.add(body);
    var halo = null;
    if (p.moving && p.extension > 0) {
      halo = shapeGroup(p, p.radius + p.extension,
                        new THREE.MeshBasicMaterial({color: MOVING, transparent: true, opacity: 0.12, depthWrite: false}));
      g.add(halo);
    }
    g.userData = {index: i, name: p.name, material: mat, halo: halo};
    scene.add(g);
    return g;
  });

  function shapeGroup(p, r, mat) {
    var g = new THREE.Group();
    if (p.kind === "box") {
      var h = p.half;
      g.add(new THREE.Mesh(new THREE.BoxBufferGeometry(2 * (h[0] + r), 2 * (h[1] + r), 2 * (h[2] + r)), mat));
    } else if (p.kind === "sphere") {
      g.add(new THREE.Mesh(new THREE.SphereBufferGeometry(Math.max(r, 1e-4), 20, 14), mat));
    } else {  // a capsule along the group's y axis, unit core length, scaled per frame
      var cyl = new THREE.Mesh(new THREE.CylinderBufferGeometry(r, r, 1, 20, 1, true), mat);
      cyl.userData.core = true;
      var s0 = new THREE.Mesh(new THREE.SphereBufferGeometry(Math.max(r, 1e-4), 20, 14), mat);
      var s1 = s0.clone();
      s0.userData.end = 0;
      s1.userData.end = 1;
      g.add(cyl, s0, s1);
    }
    return g;
  }

  var Y = new THREE.Vector3(0, 1, 0);
  function place(g, p, v) {  // v: the frame's numbers for this primitive
    g.children.forEach(function (part) {
      if (p.kind === "box") {
        part.position.set(v[0], v[1], v[2]);
        part.quaternion.set(v[4], v[5], v[6], v[3]);
      } else if (p.kind === "sphere") {
        part.position.set(v[0], v[1], v[2]);
      } else {
        var a = new THREE.Vector3(v[0], v[1], v[2]), b = new THREE.Vector3(v[3], v[4], v[5]);
        var d = b.clone().sub(a), len = d.length();
        part.children.forEach(function (m) {
          if (m.userData.core) {
            m.position.copy(a).add(b).multiplyScalar(0.5);
            m.scale.set(1, Math.max(len, 1e-6), 1);
            if (len > 1e-12) m.quaternion.setFromUnitVectors(Y, d.clone().normalize());
          } else {
            m.position.copy(m.userData.end ? b : a);
          }
        });
      }
    });
  }

  // The octree's leaves of the cycle shown, as wire cubes.
  var leafGroup = new THREE.Group();
  scene.add(leafGroup);
  var leafMat = new THREE.LineBasicMaterial({color: LEAF, transparent: true, opacity: 0.45});
  var divMat = new THREE.LineBasicMaterial({color: DIVERGE});
  var showLeaves = false, showBuffers = true;
  function cube(c, mat) {
    var e = c[3];
    var box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(e, e, e)), mat);
    box.position.set(c[0] + e / 2, c[1] + e / 2, c[2] + e / 2);
    return box;
  }

  var frameOf = {};  // cycle -> index into D.frames
  D.frames.forEach(function (f, k) { frameOf[f.cycle] = k; });
  var eventsOf = {};
  D.events.forEach(function (e) { (eventsOf[e.cycle] = eventsOf[e.cycle] || []).push(e); });
  var k = 0, playing = false, speed = 1;
  var slider = document.getElementById("timeline");
  slider.max = D.frames.length - 1;

  function show(idx) {
    k = Math.max(0, Math.min(D.frames.length - 1, idx));
    slider.value = k;
    var f = D.frames[k];
    var hot = {};
    (eventsOf[f.cycle] || []).forEach(function (e) {
      if (e.kind === "imminent-collision") { hot[e.a] = HIGHLIGHT; hot[e.b] = HIGHLIGHT; }
    });
    var dv = D.divergence && D.divergence.cycle === f.cycle ? D.divergence : null;
    if (dv) { if (dv.a >= 0) hot[dv.a] = DIVERGE; if (dv.b >= 0) hot[dv.b] = DIVERGE; }
    prims.forEach(function (g, i) {
      var v = f.shapes[i];
      if (v === 0) v = D.frames[0].shapes[i];  // a static primitive: as in the first frame
      g.visible = v !== null;
      if (v === null) return;
      place(g, D.primitives[i], v);
      g.userData.material.color.setHex(hot[i] !== undefined ? hot[i] : (D.primitives[i].moving ? MOVING : STATIC));
      if (g.userData.halo) g.userData.halo.visible = showBuffers;
    });
    while (leafGroup.children.length) leafGroup.remove(leafGroup.children[0]);
    if (showLeaves) f.leaves.forEach(function (c) { leafGroup.add(cube(c, leafMat)); });
    if (dv && dv.leaf) leafGroup.add(cube(dv.leaf, divMat));
    var pairs = (eventsOf[f.cycle] || []).map(function (e) { return "<li>" + esc(e.text) + "</li>"; }).join("");
    document.getElementById("cycle").textContent = "cycle " + f.cycle + " of " + D.cycles +
        (D.divergence && D.divergence.cycle === f.cycle ? "  (first divergence)" : "");
    document.getElementById("now").innerHTML = (pairs ? "<ul>" + pairs + "</ul>" : "<p>no event in this cycle</p>") +
        (dv ? "<p class='div'>" + esc(dv.what) + (dv.exact ? "<br>exact squared distance " + esc(dv.exact) : "") + "</p>" : "");
    render();
  }

  function esc(s) {
    return String(s).replace(/[&<>"]/g, function (c) { return {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;"}[c]; });
  }

  function project(i) {  // the pixel of primitive i's centre in the canvas, or null
    var g = prims[i];
    if (!g || !g.visible) return null;
    var box = new THREE.Box3().setFromObject(g.children[0]);
    var c = box.getCenter(new THREE.Vector3()).project(camera);
    var rect = renderer.domElement.getBoundingClientRect();
    return [Math.round(rect.left + (c.x + 1) / 2 * W), Math.round(rect.top + (1 - c.y) / 2 * H)];
  }

  function render() {
    renderer.render(scene, camera);
    var f = D.frames[k];
    var st = {cycle: f.cycle, frame: k, frames: D.frames.length, view: viewName, leaves: showLeaves,
              highlighted: [], divergence: D.divergence ? D.divergence.cycle : null};
    (eventsOf[f.cycle] || []).forEach(function (e) {
      if (e.kind === "imminent-collision") st.highlighted.push({a: e.a, b: e.b, pa: project(e.a), pb: project(e.b)});
    });
    document.getElementById("replay-state").textContent = JSON.stringify(st);
  }

  // The name of the primitive under the mouse (robot/link, or the object's).
  var ray = new THREE.Raycaster(), mouse = new THREE.Vector2(), tip = document.getElementById("tip");
  renderer.domElement.addEventListener("mousemove", function (ev) {
    var rect = renderer.domElement.getBoundingClientRect();
    mouse.set((ev.clientX - rect.left) / W * 2 - 1, -((ev.clientY - rect.top) / H) * 2 + 1);
    ray.setFromCamera(mouse, camera);
    var bodies = prims.filter(function (g) { return g.visible; }).map(function (g) { return g.children[0]; });
    var hit = ray.intersectObjects(bodies, true)[0];
    var g = hit ? hit.object : null;
    while (g && g.userData.name === undefined) g = g.parent;
    if (g) {
      tip.textContent = g.userData.name;
      tip.style.left = (ev.clientX + 12) + "px";
      tip.style.top = (ev.clientY + 12) + "px";
      tip.style.display = "block";
    } else {
      tip.style.display = "none";
    }
  });

  // The events list: click one to go to its cycle.
  var list = document.getElementById("events");
  var shown = D.events.slice(0, 2000);
  list.innerHTML = shown.map(function (e, j) {
    return "<li data-cycle='" + e.cycle + "' class='" + e.kind + "'>" + esc(e.text) + "</li>";
  }).join("") + (D.events.length > shown.length ? "<li>... " + (D.events.length - shown.length) + " more</li>" : "");
  list.addEventListener("click", function (ev) {
    var li = ev.target.closest("li");
    if (li && li.dataset.cycle !== undefined && frameOf[li.dataset.cycle] !== undefined) show(frameOf[li.dataset.cycle]);
  });
  slider.addEventListener("input", function () { show(parseInt(slider.value, 10)); });
  document.getElementById("play").addEventListener("click", function () { togglePlay(); });
  document.getElementById("speed").addEventListener("change", function (ev) { speed = parseFloat(ev.target.value); });
  document.getElementById("leaves").addEventListener("change", function (ev) { showLeaves = ev.target.checked; show(k); });
  var last = 0, acc = 0;
  function togglePlay() {
    playing = !playing;
    document.getElementById("play").textContent = playing ? "pause" : "play";
    last = performance.now();
    if (playing) requestAnimationFrame(tick);
  }
  function tick(now) {
    if (!playing) return;
    acc += (now - last) / 1000 * speed / D.cycle_s;
    last = now;
    if (acc >= 1) {
      var target = D.frames[k].cycle + Math.floor(acc);
      acc -= Math.floor(acc);
      var j = k;
      while (j + 1 < D.frames.length && D.frames[j + 1].cycle <= target) j++;
      if (j === k && k + 1 < D.frames.length) j = k + 1;
      show(j);
      if (k === D.frames.length - 1) togglePlay();
    }
    requestAnimationFrame(tick);
  }
  function onKey(ev) {
    var key = ev.key;
    if (key === "ArrowRight") show(k + 1);
    else if (key === "ArrowLeft") show(k - 1);
    else if (key === " ") togglePlay();
    else if (key === "1") setView("top");
    else if (key === "2") setView("front");
    else if (key === "3") setView("side");
    else if (key === "0") setView("orbit");
    else if (key === "o") { showLeaves = !showLeaves; document.getElementById("leaves").checked = showLeaves; show(k); }
    else if (key === "b") { showBuffers = !showBuffers; show(k); }
    else return;
    ev.preventDefault();
  }
  document.addEventListener("keydown", onKey);

  window.octoguardReplay = {show: show, setView: setView, project: project, frames: D.frames.length,
                            cycleOf: function (j) { return D.frames[j].cycle; }};
  // The start: the hash's cycle (or the divergence, or the first event), its view and keys.
  var h = {};
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
    var p = kv.split("=");
    if (p[0]) h[p[0]] = decodeURIComponent(p[1] || "");
  });
  var start = 0;
  if (h.cycle !== undefined && frameOf[h.cycle] !== undefined) start = frameOf[h.cycle];
  else if (D.divergence && frameOf[D.divergence.cycle] !== undefined) start = frameOf[D.divergence.cycle];
  if (h.leaves === "1") { showLeaves = true; document.getElementById("leaves").checked = true; }
  setView(h.view || "orbit");
  show(start);
  if (h.keys) h.keys.split(",").forEach(function (key) {
    document.dispatchEvent(new KeyboardEvent("keydown", {key: key, bubbles: true}));
  });
  document.title = D.title + " (replay)";
})();
