// The page's states, the named events that move it between them, and which controls each
// state enables (docs/web_states.md). One place decides what a button may do, so the page
// never offers an action the server would refuse.
export const States = Object.freeze({
  NoMap: 'no_map',          // loading, or no map opened yet
  Editing: 'editing',       // a map is open; start / goal / obstacles being set
  Planning: 'planning',     // a plan runs on the socket (its search may still animate)
  Planned: 'planned',       // a route is shown
  Simulating: 'simulating', // a simulation streams frames
  Paused: 'paused',         // a simulation is paused
  Uploading: 'uploading',   // a file is sent or an import runs
});

// Each event: the states it may happen in, and the state it leads to from each (the arrows
// of the diagram in docs/web_states.md). An event in any other state is a bug and throws.
const events = {
  open: { no_map: 'editing', editing: 'editing', planned: 'editing' },  // a map opened, or cleared
  plan: { editing: 'planning', planned: 'planning' },
  found: { planning: 'planned' },                                        // done: a route
  not_found: { planning: 'editing' },                                    // done: no path, cancelled, error
  run: { editing: 'simulating', planned: 'simulating' },
  pause: { simulating: 'paused' },
  resume: { paused: 'simulating' },
  run_ended: { simulating: 'planned', paused: 'planned' },              // done, or stopped
  socket_lost: { planning: 'editing', simulating: 'planned', paused: 'planned' },
  upload: { no_map: 'uploading', editing: 'uploading', planned: 'uploading' },
  uploaded: { uploading: 'editing' },
  rejected: { uploading: 'editing' },
  rejected_without_map: { uploading: 'no_map' },                         // a rejected first map
};

// Controls (by element id, or a group name), and the states they are enabled in; route:
// start and goal both set, socket: the socket is up, run: a run's frames are at hand.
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
  demonstrations: { states: ['editing', 'planned'] },
  'route-tool': { states: ['editing', 'planned'] },                              // start and goal
  'obstacle-tools': { states: ['editing', 'planned', 'simulating', 'paused'] },  // during a run they go to the server
};

export class UiState {
  constructor(onChange) {
    this.state = States.NoMap;
    this.onChange = onChange;
  }
  can(event) { return this.state in (events[event] ?? {}); }
  fire(event) {
    if (!events[event]) throw new Error(`ui state: no event '${event}'`);
    if (!this.can(event)) throw new Error(`ui state: '${event}' cannot happen in ${this.state}`);
    this.state = events[event][this.state];
    this.onChange(this.state);
  }
  is(...states) { return states.includes(this.state); }
  // Whether control id is enabled now; ctx: {route, socket, run}.
  enabled(id, ctx = {}) {
    const rule = enabledIn[id];
    if (!rule) return true;
    if (!rule.states.includes(this.state)) return false;
    if (rule.route && !ctx.route) return false;
    if (rule.socket && !ctx.socket) return false;
    if (rule.run && !ctx.run) return false;
    return true;
  }
  static controls() { return Object.keys(enabledIn); }
  static events() { return Object.keys(events); }
}
