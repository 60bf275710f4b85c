// Modal dialogs (help, gallery, projects, confirm) and short notices.
import * as api from "./api.js";
import * as g from "./geometry.js";
import * as D from "./doc.js";

const layer = () => document.getElementById("modal-layer");

export function escapeHtml(text) {
  return String(text ?? "").replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
}

let closeCurrent = null;

export function isOpen() { return !layer().hidden; }

export function closeModal() { if (closeCurrent) closeCurrent(); }

/** Show a modal; returns its element. `onClose` runs when it closes (Escape, the × or a click outside). */
export function openModal({ title, body, footer = "", narrow = false, id = "", onClose = null }) {
  closeModal();
  const host = layer();
  host.innerHTML = `<div class="modal${narrow ? " narrow" : ""}" role="dialog" aria-modal="true" aria-label="${escapeHtml(title)}" id="${id}">
    <header><h2>${escapeHtml(title)}</h2><button class="close" aria-label="Close" data-close>×</button></header>
    <div class="content">${body}</div>${footer ? `<footer>${footer}</footer>` : ""}</div>`;
  host.hidden = false;
  const modal = host.firstElementChild;
  const close = () => {
    if (closeCurrent !== close) return;
    closeCurrent = null;
    host.hidden = true; host.innerHTML = "";
    onClose?.();
  };
  closeCurrent = close;
  host.onclick = (event) => { if (event.target === host || event.target.closest("[data-close]")) close(); };
  setTimeout(() => modal.querySelector("[data-autofocus]")?.focus(), 0);
  return modal;
}

export function confirmDialog(title, message, action = "OK", danger = false) {
  return new Promise((resolve) => {
    let answered = false;
    const modal = openModal({ title, narrow: true, body: `<p>${escapeHtml(message)}</p>`,
      footer: `<button class="btn" data-close>Cancel</button><button class="btn ${danger ? "danger" : "primary"}" data-ok data-autofocus>${escapeHtml(action)}</button>`,
      onClose: () => { if (!answered) resolve(false); } });
    modal.querySelector("[data-ok]").addEventListener("click", () => { answered = true; closeModal(); resolve(true); });
  });
}

export function toast(message, kind = "") {
  let area = document.querySelector(".toast-area");
  if (!area) { area = document.createElement("div"); area.className = "toast-area"; document.body.appendChild(area); }
  const node = document.createElement("div");
  node.className = `toast ${kind}`; node.textContent = message;
  area.appendChild(node);
  setTimeout(() => node.remove(), 4200);
}

// ------------------------------------------------------------------ help

const SHORTCUTS = [
  ["Draw freehand / polygon", "D / P"], ["Select and move", "V"], ["Edit corners", "E"], ["Connect / brush regions", "C / B"],
  ["Pose B: move parts", "M"], ["Steps 1–4", "1 2 3 4"], ["Delete the selection", "Delete"], ["Undo / redo", "Ctrl+Z / Ctrl+Shift+Z"],
  ["Build", "Ctrl+Enter"], ["Play / pause", "Space"], ["Fit in view / zoom", "F / wheel, + −"], ["Pan", "drag the background, or right-drag"],
  ["Snap to grid", "G"], ["Finish / cancel a polygon", "Enter / Esc"], ["Turn in 15° steps", "Shift while turning"], ["Open / save", "Ctrl+O / Ctrl+S"],
];

export function showHelp(app, firstVisit = false) {
  const steps = [
    ["Sketch", "Draw each rigid part: drag around its outline, or click its corners with Polygon. The first part is the root: it holds the motor."],
    ["Connect", "Click a part, then its neighbour. They may be joined where they overlap (hatched), or where you brush."],
    ["Pose", "In pose B, drag parts and turn their round handles. Each joint shows at once if it can be built: green, or red with the reason."],
    ["Build", "One click designs the bars, cranks and rockers that swing it on one motor. Play it, read the report, export the files."],
  ];
  const modal = openModal({
    id: "help", title: firstVisit ? "Welcome to the chacra designer" : "How the designer works",
    body: `<p class="muted" style="margin-top:0">Design a flat character that moves on one motor, in four steps — like the ChaCra paper’s system.</p>
      <div class="help-steps">${steps.map(([h, p], i) => `<div class="help-step"><b>${i + 1}</b><h4>${h}</h4><p>${p}</p></div>`).join("")}</div>
      <h4 style="margin:6px 0 8px">Shortcuts</h4>
      <div class="shortcuts">${SHORTCUTS.map(([what, key]) => `<div><span>${what}</span><kbd>${escapeHtml(key)}</kbd></div>`).join("")}</div>
      <p class="muted small" style="margin-bottom:0">Your work is saved as you go into the projects folder (File → Projects). Undo goes back through every edit.</p>`,
    footer: `<button class="btn" data-action="help-gallery">Open an example</button><button class="btn primary" data-close data-autofocus id="help-start">${firstVisit ? "Start designing" : "Close"}</button>`,
    onClose: () => { try { localStorage.setItem("chacra.help.seen", "1"); } catch { /* private mode */ } },
  });
  modal.querySelector("[data-action=help-gallery]").addEventListener("click", () => { closeModal(); showGallery(app); });
}

// ------------------------------------------------------------------ gallery

function thumbnail(document_) {
  const points = [...D.allPoints(document_, "a"), ...D.allPoints(document_, "b")];
  const b = g.bounds(points);
  const pad = Math.max(b.x1 - b.x0, b.y1 - b.y0) * 0.06 + 2;
  const view = `${b.x0 - pad} ${-b.y1 - pad} ${b.x1 - b.x0 + 2 * pad} ${b.y1 - b.y0 + 2 * pad}`;
  const flip = (pts) => pts.map(([x, y]) => [x, -y]);
  const ghost = document_.components.map((c) => `<path d="${g.pathData(flip(D.worldOutline(document_, c.id, "b")))}" fill="none" stroke="rgba(60,50,40,0.35)" stroke-dasharray="3 3" vector-effect="non-scaling-stroke"/>`).join("");
  const parts = document_.components.map((c, i) => `<path d="${g.pathData(flip(D.worldOutline(document_, c.id, "a")))}" fill="${escapeHtml(c.color || D.PALETTE[i % D.PALETTE.length])}" fill-opacity="0.9" stroke="rgba(50,40,30,0.6)" vector-effect="non-scaling-stroke"/>`).join("");
  return `<svg viewBox="${view}" preserveAspectRatio="xMidYMid meet" aria-hidden="true">${ghost}${parts}</svg>`;
}

export async function showGallery(app) {
  const modal = openModal({ id: "gallery", title: "Gallery of examples", body: `<p class="muted">Loading the examples…</p>` });
  const result = await api.get("/api/examples");
  if (!modal.isConnected) return;
  const content = modal.querySelector(".content");
  if (!result.ok) { content.innerHTML = `<p class="conn-reason">${escapeHtml(result.error)}</p>`; return; }
  content.innerHTML = `<p class="muted" style="margin-top:0">Open a built-in character to see how it is made, then change it. Pose B is drawn dashed.</p>
    <div class="gallery">${result.data.map((item) => `<button class="gallery-card" data-example="${escapeHtml(item.name)}">
      ${thumbnail(item.document)}<div class="meta"><h4>${escapeHtml(item.title)}</h4><p>${escapeHtml(item.description)} · ${item.parts} parts</p></div></button>`).join("")}</div>`;
  content.querySelectorAll("[data-example]").forEach((card) => card.addEventListener("click", () => {
    closeModal();
    app.openExample(card.dataset.example);
  }));
}

// ------------------------------------------------------------------ projects

function when(seconds) {
  const date = new Date(seconds * 1000);
  return date.toLocaleString(undefined, { dateStyle: "medium", timeStyle: "short" });
}

export async function showProjects(app) {
  const modal = openModal({ id: "projects", title: "Projects", body: `<p class="muted">Loading…</p>` });
  const result = await api.get("/api/projects");
  if (!modal.isConnected) return;
  const content = modal.querySelector(".content");
  if (!result.ok) { content.innerHTML = `<p class="conn-reason">${escapeHtml(result.error)}</p>`; return; }
  const { folder, projects } = result.data;
  const current = app.project?.name;
  content.innerHTML = `<p class="muted" style="margin-top:0">Saved automatically as you work, in <span class="folder">${escapeHtml(folder)}</span></p>
    ${projects.length ? `<table class="projects"><thead><tr><th>Project</th><th>Parts</th><th>Saved</th><th></th></tr></thead><tbody>
      ${projects.map((p) => `<tr class="${p.name === current ? "current" : ""}"><td><b>${escapeHtml(p.title)}</b><br><span class="muted small">${escapeHtml(p.file)}</span></td>
        <td>${p.parts ?? "–"}</td><td class="small">${when(p.modified)}</td>
        <td class="actions-cell"><button class="btn" data-open="${escapeHtml(p.name)}">${p.name === current ? "Reopen" : "Open"}</button>
        <button class="btn danger" data-delete="${escapeHtml(p.name)}" title="Delete this project file">Delete</button></td></tr>`).join("")}
      </tbody></table>` : `<p>No project yet: your first edit saves one.</p>`}
    <div class="save-as"><input id="save-as-name" type="text" placeholder="Save a copy as…" value="${escapeHtml(app.store.doc?.name || "")}" maxlength="80">
      <button class="btn primary" id="save-as">Save a copy</button></div>`;
  content.querySelectorAll("[data-open]").forEach((button) => button.addEventListener("click", () => { closeModal(); app.openProject(button.dataset.open); }));
  content.querySelectorAll("[data-delete]").forEach((button) => button.addEventListener("click", async () => {
    const name = button.dataset.delete;
    closeModal();
    if (!(await confirmDialog("Delete project", `Delete ${name}.chacra.json from the projects folder? This cannot be undone.`, "Delete", true))) { showProjects(app); return; }
    const answer = await api.del(`/api/projects/${encodeURIComponent(name)}`);
    if (!answer.ok) app.status(answer.error, "error");
    else { if (app.project?.name === name) app.unbindProject(); toast(`Deleted ${name}`); }
    showProjects(app);
  }));
  content.querySelector("#save-as").addEventListener("click", async () => {
    const name = content.querySelector("#save-as-name").value.trim();
    if (await app.saveAs(name)) closeModal();
  });
}
