// The maps panel: the list of the server's maps, opening one (whole image or tiles), and the
// width and roadway-graph layers fetched for it.
import { getJson, getBytes, request } from './api.js';
import { parseGridLayer } from './protocol.js';
import { TileLayer, TILED_FROM_CELLS } from './map_tiles.js';
import { $, fmt } from './page.js';

export class MapPanel {
  constructor(page) { this.page = page; }

  async load(select) {
    const { app } = this.page;
    const { maps } = await getJson('/api/v1/maps');
    app.maps = maps;
    $('map-select').innerHTML = maps.map((m) =>
      `<option value="${m.id}">${m.id} — ${fmt(m.size_m[0], 0)}×${fmt(m.size_m[1], 0)} m, ${m.resolution} m/cell${m.read_only ? '' : ' (uploaded)'}</option>`).join('');
    const want = select || new URLSearchParams(location.search).get('map') || (maps.find((m) => m.id === 'demo') ? 'demo' : maps[0]?.id);
    if (want) { $('map-select').value = want; await this.open(want); }
  }

  async open(id) {
    const { app, view, ui, say } = this.page;
    const info = app.maps.find((m) => m.id === id);
    if (!info) return;
    const path = `/api/v1/maps/${encodeURIComponent(id)}`;
    const tiled = info.width * info.height > TILED_FROM_CELLS;
    const image = tiled ? null : await createImageBitmap(await (await request(`${path}/image`)).blob());
    app.map = info; app.widthCells = null;
    app.start = app.goal = null; app.statics = []; app.moving = []; app.agents = []; app.frames = [];
    this.page.plan.clear();
    $('comparison').tBodies[0].innerHTML = ''; $('run-metrics').tBodies[0].innerHTML = ''; this.page.plots.clear();
    if (tiled) {
      const load = async (z, x, y) => createImageBitmap(await (await request(`${path}/tiles/${z}/${x}/${y}.png`)).blob());
      view.setTiledMap(info, new TileLayer(info, load, () => view.redraw()));
    } else view.setMap(info, image);
    $('map-info').textContent = `${info.width}×${info.height} cells${tiled ? ' (drawn from tiles)' : ''}`;
    this.page.tools.showRoute();
    if (view.layers.width) await this.showWidth();
    view.scene.graph = null;
    if (view.layers.graph) await this.showGraph().catch((e) => say(e.message));
    ui.fire('open');
    this.page.scene();
  }

  async widthCells() {
    const { app } = this.page;
    if (!app.widthCells) {
      const b = await getBytes(`/api/v1/maps/${encodeURIComponent(app.map.id)}/grid?format=width`);
      app.widthCells = parseGridLayer(b.buffer, 'DWID').cells;
    }
    return app.widthCells;
  }

  async showWidth() {
    const { app, view, say } = this.page;
    // A byte a cell: too much to fetch for a map drawn from tiles.
    if (view.tiles) { say(`The roadway width layer is drawn on maps up to ${TILED_FROM_CELLS / 1e6} M cells; this one has ${fmt(app.map.width * app.map.height / 1e6, 0)} M`); return; }
    view.setWidthLayer(await this.widthCells());
  }

  // The roadway graph of the open map, fetched once per map.
  async showGraph() {
    const { app, view, say } = this.page;
    const id = app.map.id;
    const graph = await getJson(`/api/v1/maps/${encodeURIComponent(id)}/graph`);
    if (app.map?.id !== id) return;
    view.scene.graph = graph;
    say(`Roadway graph: ${graph.junctions} junctions, ${graph.dead_ends} dead ends, ${graph.edges} segments`, 'info');
    view.redraw();
  }

  bind() {
    const { view, say, app } = this.page;
    $('map-select').onchange = (e) => this.open(e.target.value).catch((err) => say(err.message));
    document.querySelectorAll('#layers input').forEach((el) => {
      el.checked = view.layers[el.dataset.layer];
      el.onchange = async () => {
        view.layers[el.dataset.layer] = el.checked;
        if (el.dataset.layer === 'width' && el.checked && app.map) await this.showWidth().catch((e) => say(e.message));
        if (el.dataset.layer === 'graph' && el.checked && app.map && !view.scene.graph) await this.showGraph().catch((e) => say(e.message));
        view.redraw();
      };
    });
  }
}
