// The three.js side of the glove's hand view, loaded on demand (HandScene
// imports this module dynamically, so three.js is a chunk of its own). Meshcat's
// conventions: z up, a grey grid on the floor, a plain background (white,
// or the card's dark in the dark scheme, following the scheme as it changes).
// Bones are cylinders coloured by their sensor's force, joints small spheres.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { onColourSchemeChange, themeColour } from '../../shared/theme';
import { type GloveHand } from './api';

export interface HandRenderer {
  /** Puts the hand in frame `points` (`[p] = [x, y, z]`), bones and the wrist in the given colours. */
  show(points: number[][], boneColours: string[], wristColour: string): void;
  dispose(): void;
}

const BONE_RADIUS = 0.0045;
const JOINT_RADIUS = 0.006;
const TIP_FROM = 16;
const Y = new THREE.Vector3(0, 1, 0);

function vec(p: number[] | undefined): THREE.Vector3 {
  return new THREE.Vector3(p?.[0] ?? 0, p?.[1] ?? 0, p?.[2] ?? 0);
}

/** The scene's colours in the current scheme. */
function sceneColours() {
  return {
    background: themeColour('--hand-bg', '#ffffff'),
    grid: themeColour('--hand-grid', '#888888'),
    gridMinor: themeColour('--hand-grid-minor', '#cccccc'),
    joint: themeColour('--hand-joint', '#4a5568'),
    tip: themeColour('--hand-tip', '#2c5282'),
  };
}

/** Builds the scene in `container`; throws when WebGL cannot start. */
export function createHandRenderer(container: HTMLElement, hand: GloveHand): HandRenderer {
  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  let colours = sceneColours();
  scene.background = new THREE.Color(colours.background);

  // Frame the camera on everything the hand reaches.
  const box = new THREE.Box3();
  for (const frame of hand.points) for (const p of frame) box.expandByPoint(vec(p));
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, 0), new THREE.Vector3(0.1, 0.1, 0.2));
  const centre = box.getCenter(new THREE.Vector3());
  const reach = Math.max(0.15, box.getSize(new THREE.Vector3()).length());

  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  camera.up.set(0, 0, 1);
  camera.position.copy(centre).add(new THREE.Vector3(1, -1.2, 0.8).normalize().multiplyScalar(reach * 1.05));
  camera.lookAt(centre);

  // The floor grid in the xy plane (GridHelper lies in xz), 10 cm cells, at z = 0.
  const span = Math.max(1, Math.ceil(2 * Math.max(Math.abs(centre.x), Math.abs(centre.y)) + reach * 2));
  const makeGrid = () => {
    const g = new THREE.GridHelper(span, span * 10, colours.grid, colours.gridMinor);
    g.rotation.x = Math.PI / 2;
    scene.add(g);
    return g;
  };
  let grid = makeGrid();
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -1, 2);
  scene.add(sun);

  const boneGeometry = new THREE.CylinderGeometry(BONE_RADIUS, BONE_RADIUS, 1, 12);
  const jointGeometry = new THREE.SphereGeometry(JOINT_RADIUS, 12, 8);
  const bones = hand.bones.map(() => {
    const mesh = new THREE.Mesh(boneGeometry, new THREE.MeshLambertMaterial({ color: 0x969ea8 }));
    scene.add(mesh);
    return mesh;
  });
  const jointMaterial = new THREE.MeshLambertMaterial({ color: colours.joint });
  const tipMaterial = new THREE.MeshLambertMaterial({ color: colours.tip });
  const wristMaterial = new THREE.MeshLambertMaterial({ color: 0x969ea8 });
  const nPoints = Math.max(0, ...hand.points.map((f) => f.length));
  const joints = Array.from({ length: nPoints }, (_, p) => {
    const mesh = new THREE.Mesh(jointGeometry, p === 0 ? wristMaterial : p >= TIP_FROM ? tipMaterial : jointMaterial);
    if (p === 0) mesh.scale.setScalar(1.8);
    scene.add(mesh);
    return mesh;
  });

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  const render = () => {
    renderer.render(scene, camera);
  };
  const resize = () => {
    const w = Math.max(1, container.clientWidth);
    const h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  };
  controls.addEventListener('change', render);
  renderer.domElement.className = 'glove-hand-canvas';
  container.appendChild(renderer.domElement);
  const observer = typeof ResizeObserver === 'undefined' ? null : new ResizeObserver(resize);
  observer?.observe(container);
  resize();

  // The grid's colours are baked into its geometry: a new scheme gets a new grid.
  const stopRecolouring = onColourSchemeChange(() => {
    colours = sceneColours();
    scene.background = new THREE.Color(colours.background);
    jointMaterial.color.set(colours.joint);
    tipMaterial.color.set(colours.tip);
    scene.remove(grid);
    grid.dispose();
    grid = makeGrid();
    render();
  });

  const a = new THREE.Vector3();
  const b = new THREE.Vector3();
  return {
    show(points, boneColours, wristColour) {
      joints.forEach((mesh, p) => {
        const at = points[p];
        mesh.visible = at !== undefined;
        if (at) mesh.position.copy(vec(at));
      });
      hand.bones.forEach(([i, j], k) => {
        const mesh = bones[k];
        if (!mesh) return;
        const pi = i === undefined ? undefined : points[i];
        const pj = j === undefined ? undefined : points[j];
        mesh.visible = pi !== undefined && pj !== undefined;
        if (!pi || !pj) return;
        a.copy(vec(pi));
        b.copy(vec(pj));
        const d = b.clone().sub(a);
        const length = d.length();
        mesh.position.copy(a).addScaledVector(d, 0.5);
        mesh.scale.set(1, Math.max(1e-6, length), 1);
        if (length > 1e-9) mesh.quaternion.setFromUnitVectors(Y, d.normalize());
        mesh.material.color.set(boneColours[k] ?? '#969ea8');
      });
      wristMaterial.color.set(wristColour);
      render();
    },
    dispose() {
      stopRecolouring();
      observer?.disconnect();
      controls.removeEventListener('change', render);
      controls.dispose();
      boneGeometry.dispose();
      jointGeometry.dispose();
      for (const m of bones) m.material.dispose();
      jointMaterial.dispose();
      tipMaterial.dispose();
      wristMaterial.dispose();
      grid.dispose();
      renderer.dispose();
      renderer.domElement.remove();
    },
  };
}
