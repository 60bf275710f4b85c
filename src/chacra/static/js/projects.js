// Autosave into the server's projects folder. Each save names the revision it replaces, so a project
// changed in another tab (or by another program) is never overwritten without asking.
import * as api from "./api.js";

const DELAY_MS = 500;

export class Autosave {
  constructor(app) {
    this.app = app;
    this.timer = null;
    this.saving = null;
    this.dirty = false;
    this.conflict = null;
    this.indicator = document.getElementById("saved");
    window.addEventListener("pagehide", () => this.flushOnExit());
  }

  get project() { return this.app.project; }

  show() {
    const p = this.project;
    let text, title = "Autosave to the projects folder", conflict = false;
    if (this.conflict) { text = "Not saved: changed elsewhere"; conflict = true; }
    else if (this.saving) text = "Saving…";
    else if (this.dirty) text = "Unsaved changes";
    else if (p) { text = `Saved · ${p.file || `${p.name}.chacra.json`}`; title = `Saved in the projects folder as ${p.file || p.name}`; }
    else text = this.app.store.doc?.components.length ? "Not saved yet: your next edit starts a project" : "";
    const node = this.indicator;
    if (node.textContent !== text) node.textContent = text;
    if (node.title !== title) node.title = title;
    node.classList.toggle("conflict", conflict);
  }

  changed() {
    if (!this.app.store.doc?.components.length) return;
    this.dirty = true;
    this.show();
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.save(), DELAY_MS);
  }

  async save({ force = false } = {}) {
    clearTimeout(this.timer);
    if (this.saving) { await this.saving; if (!this.dirty) return true; }
    if (this.conflict && !force) return false;
    const doc = this.app.store.doc;
    if (!doc?.components.length) return true;
    const version = this.app.store.version;
    const p = this.project;
    this.saving = (async () => {
      const result = p
        ? await api.put(`/api/projects/${encodeURIComponent(p.name)}`, { document: doc, base: p.revision, force })
        : await api.post("/api/projects", { document: doc });
      if (result.ok) {
        this.app.bindProject({ name: result.data.name, revision: result.data.revision, file: result.data.file });
        this.conflict = null;
        if (this.app.store.version === version) this.dirty = false;
        return true;
      }
      if (result.kind === "conflict") {
        this.conflict = result.body;
        this.app.conflict(`“${p?.name}” was changed in another tab or program since you opened it.`);
      } else {
        this.app.status(`Not saved: ${result.error}`, "error");
      }
      return false;
    })();
    this.show();
    const ok = await this.saving;
    this.saving = null;
    this.show();
    if (ok && this.dirty) this.changed();
    return ok;
  }

  flushOnExit() {
    if (!this.dirty || this.conflict) return;
    const doc = this.app.store.doc, p = this.project;
    if (!doc?.components.length) return;
    const body = JSON.stringify(p ? { document: doc, base: p.revision } : { document: doc });
    fetch(p ? `/api/projects/${encodeURIComponent(p.name)}` : "/api/projects",
      { method: p ? "PUT" : "POST", headers: { "Content-Type": "application/json" }, body, keepalive: true }).catch(() => {});
  }
}
