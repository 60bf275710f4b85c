// Background jobs (exports): progress and cancel in the job bar; every output that was made downloads,
// and a dialog names each one that failed and why.
import * as api from "./api.js";
import { openModal, closeModal, escapeHtml as h } from "./dialogs.js";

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
  async export(mechanism, outputs, { settings = null, allowUnbuildable = false } = {}) {
    if (this.current) { this.app.status(`Wait for the ${this.current.label} first, or cancel it.`, "error"); return null; }
    const body = { mechanism, outputs, allow_unbuildable: Boolean(allowUnbuildable) };
    if (settings) body.settings = settings;
    const started = await api.post("/api/jobs/export", body);
    if (!started.ok && started.kind === "unbuildable") {
      refusedDialog(this.app, started.body?.problems || [started.error]);
      this.app.status(`The cut sheets were not made: the parts cannot be cut yet (${counted(started.body?.problems?.length || 1, "problem")}; see the dialog).`, "error");
      return null;
    }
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

const counted = (count, word) => `${count} ${word}${count === 1 ? "" : "s"}`;

/** The cut sheets refused as `chacra export` refuses them: the fabrication check's problems, in the page's words. */
function refusedDialog(app, problems) {
  const rows = problems.map((text) => `<li>${h(text)}</li>`).join("");
  const modal = openModal({ id: "export-refused", narrow: true, title: `Cannot make the cut sheets yet: ${counted(problems.length, "problem")}`,
    body: `<p>The parts cannot be cut and assembled as laid out:</p><ul class="failed-outputs">${rows}</ul>
      <p>Change what each problem says, then build again; or tick <b>Build anyway</b> in Build options to make the cut sheets with these problems listed in their guide.</p>`,
    footer: `<button class="btn" data-show-problems>Show the problems</button><button class="btn primary" data-close data-autofocus>OK</button>` });
  modal.querySelector("[data-show-problems]").addEventListener("click", () => {
    closeModal();
    app.setStage("build");
    app.panel.scrollTop = 0;
  });
}

function failedDialog(job, failed, saved = []) {
  const rows = failed.map((o) => `<li><b>${h(o.name)}</b>: ${h(o.error)}</li>`).join("");
  const kept = saved.length ? `<p>These were made and downloaded: ${saved.map((s) => `<code>${h(s)}</code>`).join(", ")}.</p>` : "";
  openModal({ id: "export-failed", narrow: true, title: failed.length === 1 ? `${failed[0].name[0].toUpperCase()}${failed[0].name.slice(1)} could not be made` : "Some outputs could not be made",
    body: `<ul class="failed-outputs">${rows}</ul>${kept}`, footer: `<button class="btn primary" data-close data-autofocus>OK</button>` });
}
