// The map drawn from the server's tiles (GET /api/v1/maps/{id}/tiles/{z}/{x}/{y}.png) when it
// is too large for one image: only the tiles in view are fetched, at the level whose pixel
// is about a screen pixel; a tile still loading shows its nearest loaded coarser tile, and
// level 0 (the whole map in one tile) is loaded first as the backdrop.

// Maps of more cells than this are drawn from tiles, not one image.
export const TILED_FROM_CELLS = 4_000_000;
const IN_FLIGHT = 6;  // a browser's connections to one host
const KEEP = 384;     // tiles kept decoded (at most 256 KB each)

export class TileLayer {
  // info: the map's metadata (width, height, resolution, origin, tiles: {size, levels});
  // load(z, x, y) -> Promise<ImageBitmap>; onLoad() is called when a tile arrives.
  constructor(info, load, onLoad) {
    this.info = info;
    this.size = info.tiles.size;
    this.levels = info.tiles.levels;
    this.load = load;
    this.onLoad = onLoad;
    this.cache = new Map();    // "z/x/y" -> ImageBitmap, least recently drawn first
    this.loading = new Set();  // keys in flight
    this.queue = [];           // keys wanted and not yet asked for, in view order
    this.fetched = [];         // every key asked for, in order (the tests read it)
    this.failed = 0;
    this.want([[0, 0, 0]]);
  }

  cellsPerPixel(z) { return 2 ** (this.levels - 1 - z); }
  // Tiles across and down at level z: the level is the map halved (levels - 1 - z) times.
  columns(z) { return Math.ceil(Math.ceil(this.info.width / this.cellsPerPixel(z)) / this.size); }
  rows(z) { return Math.ceil(Math.ceil(this.info.height / this.cellsPerPixel(z)) / this.size); }
  // The level whose pixel is closest to, and not smaller than, a screen pixel.
  levelFor(pixelsPerCell) {
    const k = Math.floor(Math.log2(1 / pixelsPerCell));
    return this.levels - 1 - Math.min(this.levels - 1, Math.max(0, k));
  }
  // A tile's rectangle in world metres: [left, top, width, height].
  rect(z, x, y) {
    const { width, height, resolution } = this.info;
    const b = this.cellsPerPixel(z), m = this.size * b * resolution;
    const w = Math.min(this.size, Math.ceil(width / b) - x * this.size), h = Math.min(this.size, Math.ceil(height / b) - y * this.size);
    const top = this.info.origin[1] + height * resolution;
    return [this.info.origin[0] + x * m, top - y * m, w * b * resolution, h * b * resolution];
  }

  // The tiles of level z that cover the world rectangle [x0, x1] x [y0, y1].
  inView(z, x0, y0, x1, y1) {
    const { resolution, height, origin } = this.info;
    const m = this.size * this.cellsPerPixel(z) * resolution, top = origin[1] + height * resolution;
    const clamp = (v, n) => Math.min(n - 1, Math.max(0, Math.floor(v)));
    const c0 = clamp((x0 - origin[0]) / m, this.columns(z)), c1 = clamp((x1 - origin[0]) / m, this.columns(z));
    const r0 = clamp((top - y1) / m, this.rows(z)), r1 = clamp((top - y0) / m, this.rows(z));
    if (x1 < origin[0] || y1 < origin[1] || y0 > top || x0 > origin[0] + this.info.width * resolution) return [];
    const out = [];
    for (let y = r0; y <= r1; ++y) for (let x = c0; x <= c1; ++x) out.push([z, x, y]);
    return out;
  }

  // Asks for these tiles (and drops queued ones no longer wanted).
  want(tiles) {
    this.queue = tiles.map((t) => t.join('/')).filter((k) => !this.cache.has(k) && !this.loading.has(k));
    this.pump();
  }
  pump() {
    while (this.loading.size < IN_FLIGHT && this.queue.length) {
      const key = this.queue.shift();
      const [z, x, y] = key.split('/').map(Number);
      this.loading.add(key);
      this.fetched.push(key);
      this.load(z, x, y).then((bitmap) => {
        this.cache.set(key, bitmap);
        while (this.cache.size > KEEP) {
          const [oldest, b] = this.cache.entries().next().value;
          if (oldest === '0/0/0') { this.cache.delete(oldest); this.cache.set(oldest, b); continue; }
          b.close?.(); this.cache.delete(oldest);
        }
      }, () => { this.failed += 1; }).finally(() => {
        this.loading.delete(key);
        this.pump();
        this.onLoad();
      });
    }
  }

  // Draws what is in view through the view's world <-> screen transform.
  draw(ctx, view) {
    const [x0, y1] = view.toWorld(0, 0), [x1, y0] = view.toWorld(view.canvas.width, view.canvas.height);
    const z = this.levelFor(this.info.resolution * view.scale);
    const tiles = this.inView(z, x0, y0, x1, y1);
    this.want(tiles);
    ctx.imageSmoothingEnabled = false;
    this.blit(ctx, view, 0, 0, 0);
    for (const [tz, tx, ty] of tiles) {
      if (this.blit(ctx, view, tz, tx, ty)) continue;
      // Not loaded yet: the nearest loaded coarser tile, clipped to this one.
      for (let up = 1; up < tz; ++up) {
        const pz = tz - up, px = tx >> up, py = ty >> up;
        if (!this.cache.has(`${pz}/${px}/${py}`)) continue;
        const [l, t, w, h] = this.rect(tz, tx, ty), [sl, st] = view.toScreen(l, t);
        ctx.save();
        ctx.beginPath();
        ctx.rect(sl, st, w * view.scale, h * view.scale);
        ctx.clip();
        this.blit(ctx, view, pz, px, py);
        ctx.restore();
        break;
      }
    }
  }
  blit(ctx, view, z, x, y) {
    const key = `${z}/${x}/${y}`, bitmap = this.cache.get(key);
    if (!bitmap) return false;
    this.cache.delete(key); this.cache.set(key, bitmap);  // most recently drawn last
    const [l, t, w, h] = this.rect(z, x, y), [sl, st] = view.toScreen(l, t);
    ctx.drawImage(bitmap, sl, st, w * view.scale, h * view.scale);
    return true;
  }
}
