// The keyboard: P plan, C compare, R run, Space pause / resume, N step, Esc stop, E skip and
// A play the search animation, F fit, L follow, + / - zoom. A key presses its button only
// when the button is enabled, so the keys obey the same rules as the mouse.
import { $ } from './page.js';

const buttons = { p: 'btn-plan', c: 'btn-compare', r: 'btn-sim', ' ': 'btn-pause', n: 'btn-step', escape: 'btn-stop', e: 'btn-anim-skip', a: 'btn-anim-play' };

export function bindKeys(page) {
  const { view } = page;
  const actions = { f: () => view.fit(), l: () => page.sim.toggleFollow(), '+': () => view.zoom(1.25), '=': () => view.zoom(1.25), '-': () => view.zoom(0.8) };
  document.addEventListener('keydown', (e) => {
    if (e.target.matches('input[type=number], input[type=password], select')) return;
    const k = e.key.toLowerCase();
    if (buttons[k]) {
      if (k === ' ') e.preventDefault();
      if (!$(buttons[k]).disabled) $(buttons[k]).click();
    } else actions[k]?.();
  });
}
