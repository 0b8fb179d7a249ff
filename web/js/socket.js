// The WebSocket session, reconnected with backoff when it drops; the page is told of every
// change so it can say so.
import { currentToken } from './api.js';

export class DriftSocket {
  constructor({ onMessage, onBinary, onStatus }) {
    Object.assign(this, { onMessage, onBinary, onStatus });
    this.ws = null;
    this.delay = 500;
    this.up = false;
    this.closedByUs = false;
    this.connect();
  }
  url() {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const t = currentToken();
    return `${proto}//${location.host}/api/v1/ws${t ? '?token=' + encodeURIComponent(t) : ''}`;
  }
  connect() {
    this.onStatus('connecting');
    const ws = new WebSocket(this.url());
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => { this.up = true; this.delay = 500; this.onStatus('up'); };
    ws.onmessage = (e) => {
      if (typeof e.data === 'string') {
        let msg;
        try { msg = JSON.parse(e.data); } catch { return; }
        this.onMessage(msg);
      } else this.onBinary(e.data);
    };
    ws.onclose = () => {
      const wasUp = this.up;
      this.up = false;
      if (this.closedByUs) return;
      this.onStatus(wasUp ? 'lost' : 'down');
      setTimeout(() => this.connect(), this.delay);
      this.delay = Math.min(this.delay * 2, 8000);
    };
  }
  send(msg) {
    if (!this.up) return false;
    this.ws.send(JSON.stringify(msg));
    return true;
  }
  // Drops the connection (tests use it to show the reconnect).
  drop() { this.ws.close(); }
}
