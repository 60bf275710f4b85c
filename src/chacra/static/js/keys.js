// Keyboard shortcuts. Typing in a field is left alone (except Escape).
import { cancelPolygon, closePolygon, undoPolygonPoint } from "./tools.js";
import { closeModal, isOpen, showHelp } from "./dialogs.js";

const TOOL_KEYS = { v: ["sketch", "select"], d: ["sketch", "freehand"], p: ["sketch", "polygon"], e: ["sketch", "vertices"],
  c: ["connect", "connect"], b: ["connect", "brush"], m: ["pose", "pose"] };
const STAGE_KEYS = { 1: "sketch", 2: "connect", 3: "pose", 4: "build" };

export function installKeys(app) {
  window.addEventListener("keydown", (event) => {
    const typing = event.target.closest?.("input:not([type=range]):not([type=checkbox]):not([type=color]), textarea, select, [contenteditable]");
    const mod = event.ctrlKey || event.metaKey;
    const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
    if (key === "Escape") {
      if (isOpen()) { closeModal(); return; }
      if (typing) { event.target.blur(); return; }
      app.escape();
      return;
    }
    if (isOpen()) return;
    if (mod && key === "z" && !typing) { event.preventDefault(); if (event.shiftKey) app.redo(); else app.undo(); return; }
    if (mod && key === "y" && !typing) { event.preventDefault(); app.redo(); return; }
    if (mod && key === "s") { event.preventDefault(); app.saveNow(); return; }
    if (mod && key === "o") { event.preventDefault(); app.openFile(); return; }
    if (mod && key === "Enter") { event.preventDefault(); app.build(); return; }
    if (key === " " && !typing && !mod) {
      // Space plays and pauses, even when a button has the focus (that button is not pressed)
      event.preventDefault();
      if (!event.repeat) app.togglePlay();
      return;
    }
    if (typing || mod || event.altKey) return;
    if (key === "Delete" || key === "Backspace") {
      event.preventDefault();
      if (app.ui.polygon && key === "Backspace") { undoPolygonPoint(app); return; }
      app.deleteSelection();
      return;
    }
    if (key === "Enter" && app.ui.polygon) { event.preventDefault(); closePolygon(app); return; }
    if ((key === "a" || key === "b") && app.ui.stage === "pose") { app.setPose(key); return; }
    if (TOOL_KEYS[key]) { const [stage, tool] = TOOL_KEYS[key]; app.setStage(stage); app.setTool(tool); return; }
    if (STAGE_KEYS[key]) { app.setStage(STAGE_KEYS[key]); return; }
    if (key === "f") { app.fit(); return; }
    if (key === "g") { app.toggleSnap(); return; }
    if (key === "+" || key === "=") { app.viewport.zoomCentre(1.25); return; }
    if (key === "-" || key === "_") { app.viewport.zoomCentre(0.8); return; }
    if (key === "?" || key === "h") { showHelp(app); return; }
  });
  window.addEventListener("keyup", (event) => {
    if (event.key === " " && event.target.closest?.("button")) event.preventDefault();
  });
  // a polygon being drawn is given up when the tool changes
  app.onToolChange = () => { if (app.ui.polygon) cancelPolygon(app); };
}
