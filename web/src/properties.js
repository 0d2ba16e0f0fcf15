// The stage panel: a generic editor of one stage's canonical JSON (docs/rig-format.md). Every
// field is shown by its JSON type (numbers with a slider where the field has a natural range,
// enumerations as menus, points as x/y/z fields, KEYS as a key table) and changed through
// set_parameter at its JSON path, so a field the core learns tomorrow (new keys along a wire)
// is editable here without a change to the page or to the core's binding.

// Sliders: [min, max] as a function of the mesh's bounding-box diagonal d.
const kSliders = {
  radius: (d) => [0, d], scale: () => [0, 3], rotation: () => [0, 1], localization: () => [0.1, 8],
  rate: () => [-3, 3], stretch: () => [0.1, 3], offset: (d) => [-d, d],
};
const kChoices = {
  falloff: ['smooth', 'smoothstep', 'wyvill'], blend: ['biased', 'sum', 'max'],
  axis: ['x', 'y', 'z'], toward: ['x', 'y', 'z'], direction: ['x', 'y', 'z'],
  frame: ['rmf', 'frenet', 'up'], volume: ['none', 'keep'], interp: ['linear', 'smooth', 'step'],
  interpolation: ['bspline', 'bernstein', 'cardinal', 'catmull_rom', 'linear'],
};
// Key tracks that may be added to a stage or a wire (offered, not required: any *_keys works).
const kKeyFields = ['twist_keys', 'scale_keys', 'radius_keys'];
const kCollapsePoints = 8;  // longer point lists are folded

function el(tag, props = {}, ...children) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}
const isVec = (v) => Array.isArray(v) && v.length > 0 && v.length <= 4 && v.every((x) => typeof x === 'number');
const numText = (x) => String(x);
const join = (base, key) => (typeof key === 'number' ? `${base}[${key}]` : base ? `${base}.${key}` : key);

function numberField(value, onChange, slider) {
  const input = el('input', { type: 'number', value: numText(value), step: 'any' });
  input.onchange = () => Number.isFinite(input.valueAsNumber) && onChange(input.valueAsNumber);
  if (!slider) return input;
  const range = el('input', { type: 'range', min: slider[0], max: slider[1], step: (slider[1] - slider[0]) / 200, value });
  range.oninput = () => { input.value = range.value; };
  range.onchange = () => onChange(Number(range.value));
  return el('div', { className: 'vec' }, range, input);
}

function vecField(value, onChange) {
  const inputs = value.map((x) => el('input', { type: 'number', value: numText(x), step: 'any' }));
  for (const i of inputs) i.onchange = () => onChange(inputs.map((j) => Number(j.value)));
  return el('div', { className: 'vec' }, ...inputs);
}

// KEYS: [[t, value], ...] or {"keys": [[t, value], ...], "interp": ...} (rig-format.md).
function keysEditor(value, path, ctx) {
  const wrapped = !Array.isArray(value);
  const keys = (wrapped ? value.keys : value).map((k) => [...k]);
  const interp = wrapped ? value.interp : 'linear';
  const write = (newKeys, newInterp) => ctx.set(path, JSON.stringify(
    newInterp === 'linear' ? newKeys : { keys: newKeys, interp: newInterp }));
  const table = el('table', { className: 'keys' }, el('tr', {}, el('th', { textContent: 't' }), el('th', { textContent: 'value' })));
  keys.forEach((k, i) => {
    const cells = k.map((x, j) => {
      const input = el('input', { type: 'number', value: numText(x), step: 'any' });
      input.onchange = () => { keys[i][j] = Number(input.value); write(keys, interp); };
      return el('td', {}, input);
    });
    const remove = el('button', { textContent: '×', title: 'remove this key' });
    remove.onclick = () => { keys.splice(i, 1); write(keys, interp); };
    table.append(el('tr', {}, ...cells, el('td', {}, remove)));
  });
  const add = el('button', { textContent: '+ key' });
  add.onclick = () => {
    const last = keys[keys.length - 1] ?? [0, 0];
    keys.push([last[0] + 0.25, last[1]]);
    write(keys, interp);
  };
  const choose = choice('interp', interp, (v) => write(keys, v));
  return el('div', { className: 'group' }, el('div', { className: 'title', textContent: path.split('.').pop() }), table, el('div', { className: 'vec' }, add, choose));
}

function choice(name, value, onChange) {
  const s = el('select');
  for (const c of kChoices[name] ?? [value]) s.append(el('option', { value: c, textContent: c, selected: c === value }));
  s.onchange = () => onChange(s.value);
  return s;
}

function row(label, control) {
  return el('div', { className: 'field' }, el('label', { textContent: label }), control);
}

function addFieldRow(path, ctx) {
  const name = el('input', { type: 'text', placeholder: 'field', title: 'a field of this object, e.g. twist_keys' });
  name.setAttribute('list', 'key-fields');
  const value = el('input', { type: 'text', placeholder: 'JSON value', title: 'e.g. [[0, 0], [1, 1.57]]' });
  const add = el('button', { textContent: '+', title: 'add or set this field' });
  add.onclick = () => name.value && ctx.set(join(path, name.value), value.value || '[[0, 0], [1, 0]]');
  return el('div', { className: 'vec add-field' }, name, value, add);
}

function objectEditor(obj, path, ctx, depth) {
  const box = el('div', depth ? { className: 'group' } : {});
  for (const [key, value] of Object.entries(obj)) {
    if (key === 'type' && depth === 0) continue;
    const p = join(path, key);
    if (key.endsWith('_keys') && (Array.isArray(value) || (value && value.keys))) box.append(keysEditor(value, p, ctx));
    else if (typeof value === 'number') box.append(row(key, numberField(value, (v) => ctx.set(p, numText(v)), kSliders[key]?.(ctx.diagonal))));
    else if (typeof value === 'boolean') {
      const c = el('input', { type: 'checkbox', checked: value });
      c.onchange = () => ctx.set(p, c.checked ? 'true' : 'false');
      box.append(row(key, c));
    } else if (typeof value === 'string') {
      if (kChoices[key]) box.append(row(key, choice(key, value, (v) => ctx.set(p, JSON.stringify(v)))));
      else {
        const t = el('input', { type: 'text', value });
        t.onchange = () => ctx.set(p, JSON.stringify(t.value));
        box.append(row(key, t));
      }
    } else if (isVec(value)) box.append(row(key, vecField(value, (v) => ctx.set(p, `[${v.map(numText).join(', ')}]`))));
    else if (Array.isArray(value) && value.every(isVec)) {
      const g = el('details', { className: 'group', open: value.length <= kCollapsePoints },
        el('summary', { textContent: `${key} (${value.length})` }));
      value.forEach((v, i) => g.append(row(`[${i}]`, vecField(v, (nv) => ctx.set(`${p}[${i}]`, `[${nv.map(numText).join(', ')}]`)))));
      box.append(g);
    } else if (Array.isArray(value)) {
      value.forEach((item, i) => {
        const title = el('div', { className: 'title' }, el('span', { textContent: `${key}[${i}]` }));
        if (key === 'wires' && value.length > 1) {
          const rm = el('button', { textContent: '×', title: 'remove this wire' });
          rm.onclick = () => ctx.replace({ ...ctx.stage, wires: value.filter((_, j) => j !== i) });
          title.append(rm);
        }
        const g = typeof item === 'object' ? objectEditor(item, `${p}[${i}]`, ctx, depth + 1) : el('div');
        g.prepend(title);
        box.append(g);
      });
    } else if (value && typeof value === 'object') {
      const g = objectEditor(value, p, ctx, depth + 1);
      g.prepend(el('div', { className: 'title', textContent: key }));
      box.append(g);
    }
  }
  if (depth === 0 || path.match(/wires\[\d+\]$/)) box.append(addFieldRow(path, ctx));
  return box;
}

/// The panel for `stage` (its canonical JSON object). ctx: {diagonal, set(path, jsonText),
/// replace(stageObject)}.
export function buildProperties(stage, ctx) {
  const list = el('datalist', { id: 'key-fields' }, ...kKeyFields.map((k) => el('option', { value: k })));
  const head = el('div', { className: 'title', textContent: `${stage.type}${stage.name ? ` "${stage.name}"` : ''}` });
  return el('div', {}, list, head, objectEditor(stage, '', { ...ctx, stage }, 0));
}
