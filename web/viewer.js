// The 3-D view: a query and a result as point sets in the result's frame (the query carried by
// the motion its matched shingles verify), the matched shingle centres larger and coloured.
// Drag or the arrow keys turn it; + and - zoom.

let THREE = null;
async function loadThree() {
  if (!THREE) THREE = await import('./vendor/three.module.js');
  return THREE;
}

/// points: flat [x, y, z, ...]; motion: 4 x 4 rows or null.
function positions(points, motion) {
  const out = new Float32Array(points.length);
  for (let i = 0; i + 2 < points.length; i += 3) {
    const [x, y, z] = [points[i], points[i + 1], points[i + 2]];
    if (motion) {
      for (let r = 0; r < 3; ++r)
        out[i + r] = motion[r][0] * x + motion[r][1] * y + motion[r][2] * z + motion[r][3];
    } else {
      out[i] = x; out[i + 1] = y; out[i + 2] = z;
    }
  }
  return out;
}

export class ShapeViewer {
  constructor(container) {
    this.container = container;
    this.renderer = null;
  }

  /// layers: [{points, motion, colour, size}] (size relative to the scene's radius).
  async show(layers) {
    const T = await loadThree();
    this.clear();
    const scene = new T.Scene();
    scene.background = new T.Color(0xf7f8fa);
    const group = new T.Group();
    scene.add(group);
    const box = new T.Box3();
    const geometries = [];
    for (const layer of layers) {
      if (!layer.points || layer.points.length < 3) continue;
      const geometry = new T.BufferGeometry();
      geometry.setAttribute('position', new T.BufferAttribute(positions(layer.points, layer.motion), 3));
      geometry.computeBoundingBox();
      box.union(geometry.boundingBox);
      geometries.push([geometry, layer]);
    }
    if (box.isEmpty()) throw new Error('nothing to draw');
    const centre = box.getCenter(new T.Vector3());
    const radius = Math.max(box.getSize(new T.Vector3()).length() / 2, 1e-9);
    for (const [geometry, layer] of geometries) {
      geometry.translate(-centre.x, -centre.y, -centre.z);
      const material = new T.PointsMaterial({ color: layer.colour, size: layer.size * radius,
                                              sizeAttenuation: true });
      group.add(new T.Points(geometry, material));
    }
    const width = this.container.clientWidth || 640, height = this.container.clientHeight || 480;
    const camera = new T.PerspectiveCamera(35, width / height, radius / 100, radius * 100);
    let distance = radius / Math.tan((35 / 2) * Math.PI / 180) * 1.15;
    const place = () => { camera.position.set(0, 0, distance); camera.lookAt(0, 0, 0); };
    place();
    this.renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setSize(width, height, false);
    this.container.appendChild(this.renderer.domElement);
    const render = () => this.renderer.render(scene, camera);
    render();

    const canvas = this.renderer.domElement;
    let dragging = null;
    canvas.addEventListener('pointerdown', (e) => { dragging = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointerup', () => { dragging = null; });
    canvas.addEventListener('pointermove', (e) => {
      if (!dragging) return;
      group.rotation.y += (e.clientX - dragging[0]) * 0.01;
      group.rotation.x += (e.clientY - dragging[1]) * 0.01;
      dragging = [e.clientX, e.clientY];
      render();
    });
    this.keys = (e) => {
      const turns = { ArrowLeft: [0, -0.15], ArrowRight: [0, 0.15], ArrowUp: [-0.15, 0], ArrowDown: [0.15, 0] };
      if (turns[e.key]) {
        group.rotation.x += turns[e.key][0];
        group.rotation.y += turns[e.key][1];
      } else if (e.key === '+' || e.key === '=') {
        distance *= 0.85; place();
      } else if (e.key === '-') {
        distance /= 0.85; place();
      } else {
        return;
      }
      e.preventDefault();
      render();
    };
    this.container.addEventListener('keydown', this.keys);
  }

  clear() {
    if (this.keys) this.container.removeEventListener('keydown', this.keys);
    this.keys = null;
    if (this.renderer) {
      this.renderer.dispose();
      this.renderer.domElement.remove();
      this.renderer = null;
    }
    this.container.replaceChildren();
  }
}
