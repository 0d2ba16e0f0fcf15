// What the editor reads from and writes into the rig JSON (docs/rig-format.md), without any
// knowledge of the deformers' formulas: where a stage's movable control points are, and the
// templates of new stages. Everything else is edited generically (properties.js).

// The JSON paths of the stage's movable (deformed) control points, per type: wires move W's
// points, points and surface their deformed set, a path its curve, a lattice its points.
const kMovable = {
  wires: (st) => (st.wires ?? []).flatMap((w, i) => pts(w.deformed?.points, `wires[${i}].deformed.points`, i)),
  points: (st) => pts(st.deformed, 'deformed', 0),
  surface: (st) => pts(st.deformed?.points, 'deformed.points', 0),
  path: (st) => pts(st.curve?.points, 'curve.points', 0),
  lattice: (st) => pts(st.points, 'points', 0),
};
function pts(list, base, wire) {
  return (list ?? []).map((p, index) => ({ path: `${base}[${index}]`, wire, index, point: p }));
}

/// The draggable handles of stage `s`: {stage, path, wire, index, point}.
export function handlesOf(stage, s) {
  const f = kMovable[stage.type];
  return f ? f(stage).map((h) => ({ ...h, stage: s })) : [];
}

/// The JSON path moveControlPoint(stage, wire, index) changes (docs/editor.md): wires:
/// wires[wire].deformed.points[index]; points: deformed[index]; surface: deformed.points[index];
/// path: curve.points[index]; lattice: points[index] (wire is 0 for all but wires).
export function controlPointPath(stage, wire, index) {
  switch (stage.type) {
    case 'wires': return `wires[${wire}].deformed.points[${index}]`;
    case 'points': return `deformed[${index}]`;
    case 'surface': return `deformed.points[${index}]`;
    case 'path': return `curve.points[${index}]`;
    case 'lattice': return `points[${index}]`;
    default: throw new Error(`a ${stage.type} stage has no control points`);
  }
}

function curve(type, points) {
  const c = { type, points };
  if (type === 'bezier' && points.length > 16) c.type = 'bspline';
  if (c.type === 'bspline' && points.length < 4) c.degree = points.length - 1;
  return c;
}

/// A wire drawn through `points` (reference = deformed: it moves nothing until dragged).
export function newWire(type, points, radius) {
  return { reference: curve(type, points), deformed: curve(type, points.map((p) => [...p])), radius };
}
export function newWireStage(type, points, radius) {
  return { type: 'wires', wires: [newWire(type, points, radius)] };
}

const round = (x) => Number(x.toPrecision(4));

/// A new stage of `type` sized to the mesh's bounding box [lo, hi].
export function stageTemplate(type, lo, hi) {
  const c = lo.map((l, i) => round((l + hi[i]) / 2));
  const size = lo.map((l, i) => hi[i] - l);
  const long = size.indexOf(Math.max(...size));
  const axis = 'xyz'[long];
  const other = 'xyz'[(long + 1) % 3];
  const range = [round(lo[long]), round(hi[long])];
  const diag = Math.hypot(...size) || 1;
  switch (type) {
    case 'twist': return { type, axis, origin: c, rate: round(1.5 / (size[long] || 1)), range };
    case 'taper': return { type, axis, origin: c, rate: round(0.5 / (size[long] || 1)), range };
    case 'bend': return { type, axis, toward: other, origin: c, rate: round(1 / (size[long] || 1)), range };
    case 'shear': return { type, axis, direction: other, origin: c, rate: 0.3, range };
    case 'points': {
      const top = [...c];
      top[(long + 1) % 3] = round(hi[(long + 1) % 3]);
      return { type, reference: [top], deformed: [[...top]], radius: round(0.25 * diag) };
    }
    case 'surface': {
      // A flat 2 × 2 bilinear patch across the middle of the box, normal to its shortest side.
      const n = size.indexOf(Math.min(...size)), u = (n + 1) % 3, v = (n + 2) % 3;
      const corner = (a, b) => { const p = [...c]; p[u] = round(a ? hi[u] : lo[u]); p[v] = round(b ? hi[v] : lo[v]); return p; };
      const net = () => ({ type: 'bspline_surface', size: [2, 2], degree: [1, 1], points: [corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1)] });
      return { type, reference: net(), deformed: net(), radius: round(0.2 * diag) };
    }
    case 'path': {
      // Along the longest axis, a straight cubic from the box's start to its end: the identity
      // until its points are moved.
      const points = [0, 1, 2, 3].map((k) => {
        const p = [...c];
        p[long] = round(lo[long] + (k / 3) * size[long]);
        return p;
      });
      const up = [0, 0, 0];
      up[(long + 1) % 3] = 1;
      const origin = [...c];
      origin[long] = range[0];
      return { type, curve: { type: 'bspline', points }, axis, origin, up, frame: 'up' };
    }
    default: throw new Error(`unknown stage type ${type}`);
  }
}
