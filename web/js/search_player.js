// Plays the search back at a speed the user sets: the batches arrive as fast as the server
// finds them; the player reveals at most `cellsPerFrame` cells each animation frame.
export class SearchPlayer {
  constructor(view, onCount) {
    this.view = view;
    this.onCount = onCount;  // (opened, closed) shown so far
    this.reset();
    this.playing = true;
    this.cellsPerFrame = 2048;
    view.frameHooks.push(() => this.tick());
  }
  reset() {
    this.queue = [];   // [{cells, kind, at}] pending slices
    this.shown = { opened: 0, closed: 0 };
    this.total = { opened: 0, closed: 0 };
    this.finished = false;  // the server's search ended
    this.onDone = null;
    this.skipAll = false;  // skip the smoothing replay too
  }
  push(batch) {
    if (batch.opened.length) this.queue.push({ cells: batch.opened, kind: 0, at: 0 });
    if (batch.closed.length) this.queue.push({ cells: batch.closed, kind: 1, at: 0 });
    // Cells the server merged away for a slow client are counted, not drawn.
    this.shown.opened += batch.unlistedOpened; this.shown.closed += batch.unlistedClosed;
    this.total.opened += batch.opened.length + batch.unlistedOpened;
    this.total.closed += batch.closed.length + batch.unlistedClosed;
  }
  end(onDone) { this.finished = true; this.onDone = onDone; }
  get complete() { return this.finished && this.queue.length === 0; }
  reveal(budget) {
    while (budget > 0 && this.queue.length) {
      const q = this.queue[0];
      const n = Math.min(budget, q.cells.length - q.at);
      this.view.addSearchCells(q.cells.subarray(q.at, q.at + n), q.kind);
      if (q.kind === 0) this.shown.opened += n; else this.shown.closed += n;
      q.at += n; budget -= n;
      if (q.at === q.cells.length) this.queue.shift();
    }
    this.onCount(this.shown.opened, this.shown.closed);
    if (this.complete && this.onDone) { const f = this.onDone; this.onDone = null; f(); }
  }
  tick() { if (this.playing && (this.queue.length || (this.finished && this.onDone))) this.reveal(this.cellsPerFrame); }
  toggle() { this.playing = !this.playing; }
  step() { this.playing = false; if (this.queue.length) this.reveal(this.queue[0].cells.length - this.queue[0].at); else this.reveal(0); }
  skip() { this.skipAll = true; this.reveal(Infinity); }
}
