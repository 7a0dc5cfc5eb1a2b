// BopBop's meshes, one group per link of GET /api/model, looked up by link name. A state frame
// carries every link's world pose, so drawing is copying poses: no kinematics here, and nothing
// is allocated per frame.
import * as THREE from 'three';

const COLOURS = { trunk: 0x3b6fd8, pelvis: 0x4b5563, foot: 0x374151, leg: 0x9aa4b2 };
const SUPPORT_COLOUR = 0x1e8a4c;

function colourOf(name, model) {
  if (name === model.trunk) return COLOURS.trunk;
  if (name === model.pelvis) return COLOURS.pelvis;
  if (name === model.feet.right || name === model.feet.left) return COLOURS.foot;
  return COLOURS.leg;
}

function placeFrom(object, pose) {
  const [x, y, z] = pose.position, [w, qx, qy, qz] = pose.orientation;  // api.md: (w, x, y, z)
  object.position.set(x, y, z);
  object.quaternion.set(qx, qy, qz, w);
}

export class Robot {
  constructor(model) {
    this.model = model;
    this.root = new THREE.Group();
    this.root.name = 'bopbop';
    this.links = new Map();  // link name -> Group placed at the link frame
    this.names = [];
    this.feet = { right: model.feet.right, left: model.feet.left };
    this.supportMaterial = new THREE.MeshLambertMaterial({ color: SUPPORT_COLOUR });
    this.footMaterial = new THREE.MeshLambertMaterial({ color: COLOURS.foot });
    this.support = '';

    const materials = new Map();
    for (const link of model.links) {
      const group = new THREE.Group();
      group.name = link.name;
      const colour = colourOf(link.name, model);
      const isFoot = link.name === this.feet.right || link.name === this.feet.left;
      if (!materials.has(colour)) materials.set(colour, new THREE.MeshLambertMaterial({ color: colour }));
      for (const visual of link.visuals) {
        if (visual.shape !== 'box') continue;  // the model has boxes only (api.md); others are not drawn
        const mesh = new THREE.Mesh(new THREE.BoxGeometry(...visual.size), isFoot ? this.footMaterial : materials.get(colour));
        mesh.name = `${link.name}/visual`;
        placeFrom(mesh, visual.origin);
        group.add(mesh);
      }
      this.root.add(group);
      this.links.set(link.name, group);
      this.names.push(link.name);
    }
  }

  link(name) {
    return this.links.get(name);
  }

  // frame: a `state` message. Copies each link's world pose; marks the support foot.
  apply(frame) {
    const poses = frame.links;
    for (let i = 0; i < this.names.length; ++i) {
      const pose = poses[this.names[i]];
      if (!pose) continue;
      const group = this.links.get(this.names[i]);
      placeFrom(group, pose);
    }
    if (frame.support_foot !== this.support) this.markSupport(frame.support_foot);
    this.root.updateMatrixWorld();
  }

  markSupport(side) {
    this.support = side;
    for (const [foot, name] of Object.entries(this.feet)) {
      const material = foot === side ? this.supportMaterial : this.footMaterial;
      for (const mesh of this.links.get(name).children) mesh.material = material;
    }
  }
}
