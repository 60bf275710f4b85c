// The document and its history. Every edit is checked by the server (the command line's reader) before
// it is kept: an edit the reader refuses is not applied, and its message is shown instead.
import * as api from "./api.js";
import { clone } from "./doc.js";

const HISTORY = 300;

export class Store {
  constructor() {
    this.doc = null;          // the chacra-character document (a draft)
    this.view = null;         // the server's description of it: regions, feasibility, loose parts
    this.undoStack = [];
    this.redoStack = [];
    this.version = 0;         // bumped on every change of the document
    this.source = "<document>";
    this.queue = Promise.resolve();
    this.listeners = new Set();
    this.pending = 0;
  }

  on(listener) { this.listeners.add(listener); return () => this.listeners.delete(listener); }
  emit(type, detail) { for (const listener of this.listeners) listener(type, detail); }

  /** Open a document (a checked view from the server); the history starts afresh. */
  load(view, source) {
    this.doc = view.document; this.view = view; this.source = source || "<document>";
    this.undoStack = []; this.redoStack = [];
    this.version++;
    this.emit("load", { view });
  }

  _enqueue(task) {
    this.pending++;
    const run = this.queue.then(task).finally(() => { this.pending--; this.emit("idle"); });
    this.queue = run.catch(() => {});
    return run;
  }

  _commit(base, baseView, view, label) {
    this.undoStack.push({ doc: base, view: baseView, label });
    if (this.undoStack.length > HISTORY) this.undoStack.shift();
    this.redoStack = [];
    this.doc = view.document; this.view = view;
    this.version++;
    this.emit("change", { label });
  }

  /**
   * Edit the document: `change(copy)` edits a copy in place (return false to give up). Resolves to true when
   * the server accepted the result, false otherwise (its message is emitted as an "error").
   */
  edit(label, change) {
    return this._enqueue(async () => {
      const base = this.doc, baseView = this.view;
      const next = clone(base);
      if (change(next) === false) return false;
      const result = await api.post("/api/check", { document: next, source: this.source });
      if (!result.ok) { this.emit("error", { label, message: result.error, kind: result.kind }); return false; }
      this._commit(base, baseView, result.data, label);
      return true;
    });
  }

  /** An edit the server makes (brushing a region): `request(doc)` resolves to an api answer with the new view. */
  editRemote(label, request) {
    return this._enqueue(async () => {
      const base = this.doc, baseView = this.view;
      const result = await request(base);
      if (!result.ok) { this.emit("error", { label, message: result.error, kind: result.kind }); return false; }
      this._commit(base, baseView, result.data, label);
      return true;
    });
  }

  canUndo() { return this.undoStack.length > 0; }
  canRedo() { return this.redoStack.length > 0; }

  undo() {
    return this._enqueue(async () => {
      const entry = this.undoStack.pop();
      if (!entry) return false;
      this.redoStack.push({ doc: this.doc, view: this.view, label: entry.label });
      this.doc = entry.doc; this.view = entry.view; this.version++;
      this.emit("change", { label: `undo ${entry.label}`, undo: true });
      return true;
    });
  }

  redo() {
    return this._enqueue(async () => {
      const entry = this.redoStack.pop();
      if (!entry) return false;
      this.undoStack.push({ doc: this.doc, view: this.view, label: entry.label });
      this.doc = entry.doc; this.view = entry.view; this.version++;
      this.emit("change", { label: `redo ${entry.label}`, redo: true });
      return true;
    });
  }

  /** The server's feasibility answer for a connection, from the last check. */
  connectionView(parent, child) {
    return this.view?.connections?.find((c) => c.parent === parent && c.child === child) || null;
  }
}
