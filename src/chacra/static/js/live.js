// Live feasibility while dragging, over a WebSocket. At most one message is in flight: while the server
// answers, only the newest document waits, so the feedback never lags behind the mouse.
import * as api from "./api.js";

export class Live {
  constructor(onReply) {
    this.onReply = onReply;
    this.seq = 0;
    this.inFlight = null;
    this.latest = null;
    this.socket = null;
    this.retry = 250;
    this.connected = false;
  }

  connect() {
    const protocol = location.protocol === "https:" ? "wss" : "ws";
    let socket;
    try { socket = new WebSocket(`${protocol}://${location.host}/api/live`); } catch { this._later(); return; }
    this.socket = socket;
    socket.onopen = () => { this.connected = true; this.retry = 250; this.inFlight = null; this.flush(); };
    socket.onclose = () => {
      this.connected = false;
      if (this.inFlight) { this.inFlight = null; this.flush(); }
      this._later();
    };
    socket.onerror = () => {};
    socket.onmessage = (event) => {
      let reply;
      try { reply = JSON.parse(event.data); } catch { return; }
      this.inFlight = null;
      this.onReply(reply);
      this.flush();
    };
  }

  _later() {
    setTimeout(() => this.connect(), this.retry);
    this.retry = Math.min(this.retry * 2, 5000);
  }

  /** Ask about `doc`; returns the request's sequence number. */
  request(doc, source) {
    this.seq += 1;
    this.latest = { seq: this.seq, doc, source };
    this.flush();
    return this.seq;
  }

  flush() {
    if (this.inFlight || !this.latest) return;
    const { seq, doc, source } = this.latest;
    this.latest = null;
    this.inFlight = seq;
    this.sentAt = performance.now();
    if (this.connected && this.socket?.readyState === WebSocket.OPEN) {
      this.socket.send(JSON.stringify({ seq, document: doc, source }));
      return;
    }
    // no WebSocket (yet): the same check over HTTP
    api.post("/api/check", { document: doc, source }).then((result) => {
      this.inFlight = null;
      this.onReply(result.ok
        ? { seq, connections: result.data.connections.map((c) => c.feasibility), unconnected: result.data.unconnected }
        : { seq, error: result.error, kind: result.kind });
      this.flush();
    });
  }
}
