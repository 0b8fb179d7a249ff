// What every panel of the page uses: element look-up, number formatting, the message line,
// and file downloads.
export const $ = (id) => document.getElementById(id);
export const fmt = (v, d = 2) => (Number.isFinite(v) ? v.toFixed(d) : '—');

// The message line: errors stay 8 s, notes 3 s.
export function messageLine(el) {
  let timer = null;
  return (text, kind = 'error') => {
    el.textContent = text;
    el.className = kind;
    el.hidden = false;
    clearTimeout(timer);
    timer = setTimeout(() => { el.hidden = true; }, kind === 'error' ? 8000 : 3000);
  };
}

export function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob); a.download = name; a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// What is on screen besides the map: the open map, start and goal, obstacles and agents
// being edited, the plan, the run. One object, owned by main.js, shared by the panels.
export function newModel() {
  return {
    maps: [], map: null, start: null, goal: null, statics: [], moving: [], agents: [], nextId: 1,
    plan: null, tried: [], frames: [], run: null, lastRun: null, widthCells: null, ref: 0, job: null,
  };
}
