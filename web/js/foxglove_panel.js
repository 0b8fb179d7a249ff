// The Foxglove panel: the Foxglove WebSocket of this server (with the token, if any), and
// the topics of this page's session on it.
import { currentToken } from './api.js';
import { $ } from './page.js';

export class FoxglovePanel {
  constructor(page) { this.page = page; }

  // From the session's hello message.
  show(hello) {
    if (!hello.foxglove) return;
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const t = currentToken();
    $('foxglove-url').value = `${proto}//${location.host}${hello.foxglove.path}${t ? '?token=' + encodeURIComponent(t) : ''}`;
    $('foxglove-topics').textContent = hello.foxglove.topics;
  }

  async copyUrl() {
    const { say } = this.page;
    try {
      await navigator.clipboard.writeText($('foxglove-url').value);
      say('Foxglove URL copied', 'info');
    } catch {
      $('foxglove-url').select();  // no clipboard (plain http beyond localhost): select it for Ctrl+C
      say('Select and copy the URL (the browser gives this page no clipboard)', 'info');
    }
  }

  bind() { $('btn-foxglove-copy').onclick = () => this.copyUrl(); }
}
