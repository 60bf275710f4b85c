// Background jobs (exports): progress and cancel in the job bar; every output that was made downloads,
// and a dialog names each one that failed and why.
import * as api from "./api.js";
import { openModal, escapeHtml as h } from "./dialogs.js";

const POLL_MS = 120;

export class Jobs {
  constructor(app) {
    this.app = app;
    this.box = document.getElementById("job");
    this.text = this.box.querySelector(".job-text");
    this.bar = this.box.querySelector(".job-bar i");
    this.current = null;
    this.box.querySelector("#job-cancel").addEventListener("click", () => this.cancel());
  }

  get busy() { return Boolean(this.current); }

  /** Start an export job of `outputs` for the built mechanism; resolves when it has ended. */
  async export(mechanism, outputs) {
    if (this.current) { this.app.status(`Wait for the ${this.current.label} first, or cancel it.`, "error"); return null; }
    const started = await api.post("/api/jobs/export", { mechanism, outputs });
    if (!started.ok) { this.app.status(started.error, "error"); return null; }
    return this.follow(started.data);
  }

  async follow(job) {
    this.current = job;
    this.show(job);
    while (job.state === "running") {
      await new Promise((resolve) => setTimeout(resolve, POLL_MS));
      const next = await api.get(`/api/jobs/${job.id}`);
      if (!next.ok) { job = { ...job, state: "failed", error: next.error }; break; }
      job = next.data;
      this.current = job;
      this.show(job);
    }
    this.current = null;
    this.box.hidden = true;
    await this.finish(job);
    return job;
  }

  show(job) {
    this.box.hidden = false;
    this.box.dataset.state = job.state;
    this.text.textContent = `${job.label[0].toUpperCase()}${job.label.slice(1)}: ${job.message}… ${Math.round(job.progress * 100)}%`;
    this.bar.style.width = `${Math.round(job.progress * 100)}%`;
  }

  async cancel() {
    if (!this.current) return;
    this.text.textContent = `Cancelling the ${this.current.label}…`;
    await api.del(`/api/jobs/${this.current.id}`);
  }

  async finish(job) {
    const app = this.app;
    if (job.state === "cancelled") { app.status(`Cancelled the ${job.label}.`); return; }
    if (job.state === "failed") {
      failedDialog(job, [{ name: job.label, error: job.error }]);
      app.status(`The ${job.label} could not be made: ${job.error}`, "error");
      return;
    }
    const saved = [];
    for (const output of job.outputs.filter((o) => o.ok)) {
      const file = await api.get(`/api/jobs/${job.id}/outputs/${output.index}`);
      if (!file.ok) { output.ok = false; output.error = file.error; continue; }
      api.saveBlob(file.blob, file.filename || output.filename);
      saved.push(output.filename);
    }
    const failed = job.outputs.filter((o) => !o.ok);
    if (failed.length) {
      failedDialog(job, failed, saved);
      app.status(`${saved.length ? `Exported ${saved.join(", ")}; ` : ""}${failed.map((o) => o.name).join(", ")} could not be made (see the dialog).`, "error");
    } else {
      app.status(`Exported ${saved.join(", ")} in ${job.seconds.toFixed(1)} s.`, "ok");
    }
  }
}

function failedDialog(job, failed, saved = []) {
  const rows = failed.map((o) => `<li><b>${h(o.name)}</b>: ${h(o.error)}</li>`).join("");
  const kept = saved.length ? `<p>These were made and downloaded: ${saved.map((s) => `<code>${h(s)}</code>`).join(", ")}.</p>` : "";
  openModal({ id: "export-failed", narrow: true, title: failed.length === 1 ? `${failed[0].name[0].toUpperCase()}${failed[0].name.slice(1)} could not be made` : "Some outputs could not be made",
    body: `<ul class="failed-outputs">${rows}</ul>${kept}`, footer: `<button class="btn primary" data-close data-autofocus>OK</button>` });
}
