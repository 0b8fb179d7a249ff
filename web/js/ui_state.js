// The page's states and which controls each enables (docs/web_states.md). One place decides
// what a button may do, so the page never offers an action the server would refuse.
export const States = Object.freeze({
  NoMap: 'no_map',          // loading, or no map opened yet
  Editing: 'editing',       // a map is open; start / goal / obstacles being set
  Planning: 'planning',     // a plan runs on the socket (its search may still animate)
  Planned: 'planned',       // a route is shown
  Simulating: 'simulating', // a simulation streams frames
  Paused: 'paused',         // a simulation is paused
  Uploading: 'uploading',   // a file is sent or an import runs
});

const transitions = {
  no_map: ['editing', 'uploading'],
  editing: ['planning', 'planned', 'uploading', 'editing', 'no_map', 'simulating'],
  planning: ['planned', 'editing'],
  planned: ['planning', 'simulating', 'editing', 'uploading', 'planned', 'no_map'],
  simulating: ['paused', 'planned', 'editing'],
  paused: ['simulating', 'planned', 'editing'],
  uploading: ['editing', 'no_map', 'planned'],
};

// Controls by id, and the states they are enabled in ('route' = start and goal both set).
const enabledIn = {
  'btn-plan': { states: ['editing', 'planned'], route: true, socket: true },
  'btn-compare': { states: ['editing', 'planned'], route: true },
  'btn-clear': { states: ['editing', 'planned'] },
  'btn-sim': { states: ['editing', 'planned'], route: true, socket: true },
  'btn-pause': { states: ['simulating', 'paused'], socket: true },
  'btn-step': { states: ['paused'], socket: true },
  'btn-stop': { states: ['simulating', 'paused', 'planning'], socket: true },
  'btn-anim-play': { states: ['planning', 'planned'] },
  'btn-anim-step': { states: ['planning', 'planned'] },
  'btn-anim-skip': { states: ['planning', 'planned'] },
  'map-select': { states: ['no_map', 'editing', 'planned'] },
  'upload-input': { states: ['no_map', 'editing', 'planned'] },
  'btn-save': { states: ['editing', 'planned'] },
  'load-input': { states: ['editing', 'planned', 'no_map'] },
  'btn-export': { states: ['planned', 'editing', 'paused'], run: true },
  'btn-export-mcap': { states: ['planned', 'editing', 'paused'], run: true },
};

export class UiState {
  constructor(onChange) {
    this.state = States.NoMap;
    this.onChange = onChange;
  }
  go(next) {
    if (next !== this.state && !transitions[this.state].includes(next))
      throw new Error(`ui state: ${this.state} -> ${next} is not a transition`);
    this.state = next;
    this.onChange(next);
  }
  is(...states) { return states.includes(this.state); }
  // Whether control id is enabled now; ctx: {route, socket, run}.
  enabled(id, ctx) {
    const rule = enabledIn[id];
    if (!rule) return true;
    if (!rule.states.includes(this.state)) return false;
    if (rule.route && !ctx.route) return false;
    if (rule.socket && !ctx.socket) return false;
    if (rule.run && !ctx.run) return false;
    return true;
  }
  static controls() { return Object.keys(enabledIn); }
}
