// Files in and out: open and download .chacra.json, import an SVG drawing, trace over an image, export.
import * as api from "./api.js";
import * as D from "./doc.js";
import * as g from "./geometry.js";

function pick(input) {
  return new Promise((resolve) => {
    input.value = "";
    input.onchange = () => resolve(input.files?.[0] || null);
    input.click();
  });
}

export async function openCharacterFile(app, file = null) {
  file = file || await pick(document.getElementById("file-open"));
  if (!file) return;
  const result = await api.upload(`/api/open?name=${encodeURIComponent(file.name)}`, await file.arrayBuffer(), "application/json");
  if (!result.ok) { app.status(result.error, "error"); return; }
  app.openView(result.data, { project: null, source: file.name });
  app.status(`Opened ${file.name}. Your edits are saved as a new project.`);
}

export async function downloadCharacter(app) {
  if (!app.store.doc.components.length) { app.status("Nothing to save yet: draw a part first.", "error"); return; }
  const result = await api.post("/api/download", { document: app.store.doc, source: app.store.source });
  if (!result.ok) { app.status(result.error, "error"); return; }
  api.saveBlob(result.blob, result.filename || "character.chacra.json");
  app.status(`Downloaded ${result.filename}.`);
}

export async function importSvg(app, file = null) {
  file = file || await pick(document.getElementById("file-svg"));
  if (!file) return;
  const result = await api.upload(`/api/import/svg?name=${encodeURIComponent(file.name)}`, await file.arrayBuffer(), "image/svg+xml");
  if (!result.ok) { app.status(result.error, "error"); return; }
  const { components, notes } = result.data;
  const ids = [];
  const ok = await app.commit(`import ${file.name}`, (doc) => {
    // place the drawing to the right of what is there
    const existing = D.allPoints(doc, "a");
    const shift = existing.length ? g.bounds(existing).x1 + 20 - g.bounds(components.flatMap((c) => c.outline)).x0 : 0;
    for (const part of components) {
      const base = part.id;
      let id = base, n = 2;
      while (D.component(doc, id)) id = `${base}-${n++}`;
      ids.push(D.addPart(doc, part.outline.map(([x, y]) => [x + shift, y]), { id, color: part.color }));
    }
  });
  if (!ok) return;
  app.setStage("sketch");
  app.fit();
  app.status(`Imported ${ids.length} part${ids.length === 1 ? "" : "s"} from ${file.name}${notes.length ? ` (${notes.join("; ")})` : ""}. Next: connect them.`);
}

export async function chooseBackground(app, file = null) {
  file = file || await pick(document.getElementById("file-image"));
  if (!file) return;
  if (!file.type.startsWith("image/")) { app.status(`${file.name}: not an image`, "error"); return; }
  const href = await new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onload = () => resolve(reader.result);
    reader.onerror = () => reject(reader.error);
    reader.readAsDataURL(file);
  });
  const size = await new Promise((resolve) => {
    const image = new Image();
    image.onload = () => resolve([image.naturalWidth || 400, image.naturalHeight || 300]);
    image.onerror = () => resolve([400, 300]);
    image.src = href;
  });
  app.ui.background = { href, natural: size, opacity: 0.5, x: 0, y: 0, width: size[0], height: size[1] };
  fitBackground(app);
  app.setStage("sketch");
  app.setTool("freehand");
  app.status(`Tracing over ${file.name}: draw each part over it. The image is not saved in the character.`);
}

export function fitBackground(app) {
  const image = app.ui.background;
  if (!image) return;
  const vp = app.viewport;
  const { width, height } = vp.size();
  const [left, top] = vp.toWorld([width * 0.1, height * 0.1]);
  const [right, bottom] = vp.toWorld([width * 0.9, height * 0.9]);
  const aspect = image.natural[1] / image.natural[0];
  let w = right - left, hgt = w * aspect;
  if (hgt > top - bottom) { hgt = top - bottom; w = hgt / aspect; }
  image.width = w; image.height = hgt;
  image.x = (left + right) / 2 - w / 2; image.y = (top + bottom) / 2 + hgt / 2;
  app.render();
}

export function setBackgroundWidth(app, width) {
  const image = app.ui.background;
  if (!image || !(width > 0)) return;
  const cx = image.x + image.width / 2, cy = image.y - image.height / 2;
  image.width = width; image.height = width * image.natural[1] / image.natural[0];
  image.x = cx - image.width / 2; image.y = cy + image.height / 2;
  app.render();
}

export async function exportFile(app, kind) {
  if (!app.mechanismCurrent()) {
    const built = await app.build({ play: false });
    if (!built) return;
  }
  // the cut sheets are made for the hardware the build used, and refused (as by chacra export) unless built anyway
  const used = app.ui.mechanism.result.options || {};
  const settings = Object.fromEntries(["pin", "hole", "thickness"].filter((key) => used[key] != null).map((key) => [key, used[key]]));
  await app.jobs.export(app.ui.mechanism.result.mechanism, [kind],
    { settings: Object.keys(settings).length ? settings : null, allowUnbuildable: Boolean(used.allow_unbuildable) });
}
