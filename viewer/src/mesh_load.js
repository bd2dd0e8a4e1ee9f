// Mesh geometry for the bottom layer: a PLY file (binary or ASCII, through three's PLYLoader;
// dsgx writes x y z, red green blue, class_id) or the `mesh` key of a Spark-DSG file
// ({points: [[x,y,z]], colors: [{r,g,b,a}], faces: [[i,j,k]]}).
import * as THREE from 'three';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';
import { DsgError } from './dsg_model.js';

// Geometry from PLY bytes; throws DsgError when they are not a usable PLY mesh.
export function geometryFromPly(buffer) {
  const magic = new TextDecoder().decode(new Uint8Array(buffer, 0, Math.min(4, buffer.byteLength)));
  if (magic !== 'ply\n' && magic !== 'ply\r') throw new DsgError('not a PLY file');
  let geometry;
  try {
    geometry = new PLYLoader().parse(buffer);
  } catch (e) {
    throw new DsgError(`unreadable PLY (${e.message})`);
  }
  const position = geometry.getAttribute('position');
  if (!position || position.count === 0) throw new DsgError('the mesh has no vertices');
  for (const v of position.array) {
    if (!Number.isFinite(v)) throw new DsgError('non-finite vertex coordinate');
  }
  return geometry;
}

// Geometry from a Spark-DSG `mesh` object, or null when it has no faces.
export function geometryFromDsgMesh(mesh) {
  const points = mesh?.points;
  const faces = mesh?.faces;
  if (!Array.isArray(points) || !Array.isArray(faces) || faces.length === 0) return null;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(points.flat(), 3));
  const indices = faces.flat();
  for (const i of indices) {
    if (!Number.isInteger(i) || i < 0 || i >= points.length) throw new DsgError(`mesh: face index ${i} out of range`);
  }
  geometry.setIndex(indices);
  if (Array.isArray(mesh.colors) && mesh.colors.length === points.length) {
    const c = new THREE.Color();
    const rgb = mesh.colors.flatMap((k) => {
      c.setRGB(k.r / 255, k.g / 255, k.b / 255, THREE.SRGBColorSpace);
      return [c.r, c.g, c.b];
    });
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(rgb, 3));
  }
  return geometry;
}
