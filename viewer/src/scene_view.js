// The three.js view of a scene graph: the mesh at the bottom and each layer of nodes lifted
// above it (objects and agents, places, rooms, building), with intra- and inter-layer edges,
// room labels, picking by ray cast and an orbit camera (z up, metres). Renders on demand.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { CSS2DObject, CSS2DRenderer } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import { kLayers, labelOf } from './dsg_model.js';
import { makeColorizer } from './colors.js';

const kRadius_m = { objects: 0.12, agents: 0.05, places: 0.08, rooms: 0.25, building: 0.35 };
const kNodeLayers = kLayers.filter((l) => l.key !== 'mesh');
const kLevel = Object.fromEntries(kLayers.map((l) => [l.key, l.level]));

export class SceneView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    this.labels.domElement.className = 'labels';
    container.appendChild(this.labels.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f4f0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, -5, 10);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 1000);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());

    this.lift_m = 2.5;
    this.visible = Object.fromEntries(kLayers.map((l) => [l.key, true]));
    this.colorMode = 'class';
    this.graph = null;
    this.groups = {};        // layer key -> THREE.Group of that layer's drawables
    this.instanced = {};     // layer key -> { mesh: InstancedMesh, nodes: [node] }
    this.meshObject = null;
    this.selected = null;
    this.marker = new THREE.Mesh(
      new THREE.SphereGeometry(1, 16, 12),
      new THREE.MeshBasicMaterial({ color: 0xff00ff, wireframe: true }),
    );
    this.marker.visible = false;
    this.scene.add(this.marker);
    this.pending = false;

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.labels.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderNow();
    });
  }

  renderNow() {
    this.renderer.render(this.scene, this.camera);
    this.labels.render(this.scene, this.camera);
  }

  // World position of a node as drawn (lifted by its layer's level).
  drawnPosition(node) {
    const [x, y, z] = node.position;
    return new THREE.Vector3(x, y, z + kLevel[node.viewerLayer] * this.lift_m);
  }

  setGraph(graph) {
    for (const key of Object.keys(this.groups)) this.disposeGroup(key);
    this.graph = graph;
    this.selected = null;
    this.marker.visible = false;
    for (const layer of kNodeLayers) {
      const nodes = [...graph.nodes.values()].filter((n) => n.viewerLayer === layer.key).sort((a, b) => (a.id < b.id ? -1 : 1));
      const group = new THREE.Group();
      group.name = layer.key;
      this.scene.add(group);
      this.groups[layer.key] = group;
      const geometry = new THREE.SphereGeometry(kRadius_m[layer.key], 16, 12);
      const mesh = new THREE.InstancedMesh(geometry, new THREE.MeshLambertMaterial(), Math.max(1, nodes.length));
      mesh.count = nodes.length;
      group.add(mesh);
      this.instanced[layer.key] = { mesh, nodes };
      if (layer.key === 'rooms' || layer.key === 'building') {
        for (const n of nodes) {
          const div = document.createElement('div');
          div.className = 'node-label';
          div.textContent = `${labelOf(n)} (${n.symbol})`;
          const label = new CSS2DObject(div);
          label.userData.node = n;
          group.add(label);
        }
      }
    }
    this.edgeGroup = new THREE.Group();
    this.scene.add(this.edgeGroup);
    this.rebuildGeometry();
    this.applyColors();
    this.frameAll();
  }

  disposeGroup(key) {
    const group = this.groups[key];
    group.traverse((o) => {
      o.geometry?.dispose();
      o.material?.dispose();
      if (o.isCSS2DObject) o.element.remove();
    });
    this.scene.remove(group);
    delete this.groups[key];
  }

  // Positions of everything that depends on the lift: node instances, labels, boxes, edges.
  rebuildGeometry() {
    if (!this.graph) return;
    const m = new THREE.Matrix4();
    for (const layer of kNodeLayers) {
      const { mesh, nodes } = this.instanced[layer.key];
      nodes.forEach((n, i) => mesh.setMatrixAt(i, m.makeTranslation(this.drawnPosition(n))));
      mesh.instanceMatrix.needsUpdate = true;
      mesh.computeBoundingSphere();
      for (const child of this.groups[layer.key].children) {
        if (child.isCSS2DObject) child.position.copy(this.drawnPosition(child.userData.node)).add(new THREE.Vector3(0, 0, 0.4));
      }
    }
    this.rebuildBoxes();
    this.rebuildEdges();
    if (this.selected) this.placeMarker(this.selected);
    if (this.meshObject) this.meshObject.visible = this.visible.mesh;
    this.requestRender();
  }

  // Object bounding boxes as wire frames (center, dimensions, rotation from the attributes).
  rebuildBoxes() {
    const group = this.groups.objects;
    const old = group.getObjectByName('boxes');
    if (old) {
      old.geometry.dispose();
      group.remove(old);
    }
    const points = [];
    const corner = new THREE.Vector3();
    const lift = kLevel.objects * this.lift_m;
    for (const n of this.instanced.objects.nodes) {
      const box = n.attributes.bounding_box;
      if (!box || box.type === 'INVALID' || !Array.isArray(box.dimensions)) continue;
      const c = box.world_P_center ?? n.position;
      const r = box.world_R_center ?? { w: 1, x: 0, y: 0, z: 0 };
      const q = new THREE.Quaternion(r.x, r.y, r.z, r.w);
      const half = box.dimensions.map((d) => d / 2);
      const at = (sx, sy, sz) => corner.set(sx * half[0], sy * half[1], sz * half[2]).applyQuaternion(q)
        .add(new THREE.Vector3(c[0], c[1], c[2] + lift)).clone();
      const v = [];
      for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) v.push(at(sx, sy, sz));
      // Corner index bits: x = 4, y = 2, z = 1; edges join corners one bit apart.
      for (let i = 0; i < 8; ++i) for (const bit of [1, 2, 4]) if (!(i & bit)) points.push(v[i], v[i | bit]);
    }
    const lines = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(points),
      new THREE.LineBasicMaterial({ color: 0x1d5c8f }));
    lines.name = 'boxes';
    group.add(lines);
  }

  rebuildEdges() {
    for (const child of [...this.edgeGroup.children]) {
      child.geometry.dispose();
      child.material.dispose();
      this.edgeGroup.remove(child);
    }
    const intra = new Map();
    const inter = [];
    for (const e of this.graph.edges) {
      const a = this.graph.nodes.get(e.source);
      const b = this.graph.nodes.get(e.target);
      if (!this.visible[a.viewerLayer] || !this.visible[b.viewerLayer]) continue;
      if (a.viewerLayer === b.viewerLayer) {
        if (!intra.has(a.viewerLayer)) intra.set(a.viewerLayer, []);
        intra.get(a.viewerLayer).push(this.drawnPosition(a), this.drawnPosition(b));
      } else {
        inter.push(this.drawnPosition(a), this.drawnPosition(b));
      }
    }
    for (const [key, points] of intra) {
      this.edgeGroup.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(points),
        new THREE.LineBasicMaterial({ color: key === 'agents' ? 0xc46a12 : 0x333333 })));
    }
    this.edgeGroup.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(inter),
      new THREE.LineBasicMaterial({ color: 0x777777, transparent: true, opacity: 0.35 })));
  }

  applyColors() {
    if (!this.graph) return;
    const colorOf = makeColorizer(this.graph, this.colorMode);
    for (const layer of kNodeLayers) {
      const { mesh, nodes } = this.instanced[layer.key];
      nodes.forEach((n, i) => mesh.setColorAt(i, colorOf(n)));
      if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
    }
    this.requestRender();
  }

  setColorMode(mode) {
    this.colorMode = mode;
    this.applyColors();
  }

  setLift(lift_m) {
    this.lift_m = lift_m;
    if (this.meshObject) this.meshObject.position.z = 0;
    this.rebuildGeometry();
  }

  setLayerVisible(key, on) {
    this.visible[key] = on;
    if (this.groups[key]) this.groups[key].visible = on;
    if (key === 'mesh' && this.meshObject) this.meshObject.visible = on;
    if (this.selected && this.selected.viewerLayer === key && !on) this.marker.visible = false;
    this.rebuildGeometry();
  }

  // A BufferGeometry with optional per-vertex `color`, drawn at the bottom level.
  setMesh(geometry) {
    if (this.meshObject) {
      this.meshObject.geometry.dispose();
      this.scene.remove(this.meshObject);
    }
    if (!geometry.getAttribute('normal')) geometry.computeVertexNormals();
    const hasColor = Boolean(geometry.getAttribute('color'));
    const material = new THREE.MeshLambertMaterial({ vertexColors: hasColor, color: hasColor ? 0xffffff : 0xbbbbbb, side: THREE.DoubleSide });
    this.meshObject = new THREE.Mesh(geometry, material);
    this.meshObject.name = 'mesh';
    this.meshObject.visible = this.visible.mesh;
    this.scene.add(this.meshObject);
    if (!this.graph) this.frameAll();
    this.requestRender();
  }

  // Points the camera at the whole drawing from the south-west, above.
  frameAll() {
    const box = new THREE.Box3();
    if (this.graph) for (const n of this.graph.nodes.values()) box.expandByPoint(this.drawnPosition(n));
    if (this.meshObject) box.expandByObject(this.meshObject);
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
    const center = box.getCenter(new THREE.Vector3());
    const radius = Math.max(1, box.getSize(new THREE.Vector3()).length() / 2);
    const distance = radius / Math.sin((this.camera.fov * Math.PI) / 360);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(-0.45, -0.75, 0.5).normalize().multiplyScalar(distance));
    this.camera.near = distance / 100;
    this.camera.far = distance * 10;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  // Moves the orbit target to a node (keeping the view direction).
  focus(node) {
    const p = this.drawnPosition(node);
    this.camera.position.add(p.clone().sub(this.controls.target));
    this.controls.target.copy(p);
    this.controls.update();
    this.requestRender();
  }

  placeMarker(node) {
    this.marker.position.copy(this.drawnPosition(node));
    this.marker.scale.setScalar(kRadius_m[node.viewerLayer] * 1.8);
    this.marker.visible = this.visible[node.viewerLayer];
  }

  select(node) {
    this.selected = node;
    if (node) this.placeMarker(node);
    else this.marker.visible = false;
    this.requestRender();
  }

  // The node under client pixel (x, y), or null: the nearest hit among visible layers.
  pick(clientX, clientY) {
    if (!this.graph) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    const targets = kNodeLayers.filter((l) => this.visible[l.key]).map((l) => this.instanced[l.key].mesh);
    const hit = ray.intersectObjects(targets, false).find((h) => h.instanceId !== undefined);
    if (!hit) return null;
    const entry = Object.values(this.instanced).find((e) => e.mesh === hit.object);
    return entry.nodes[hit.instanceId];
  }

  // Client pixel coordinates of a node's drawn centre (for tests and tooling).
  screenPositionOf(node) {
    this.camera.updateMatrixWorld();
    const p = this.drawnPosition(node).project(this.camera);
    const rect = this.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }
}
