// The binary layouts the server sends, in one place: the search batches of the WebSocket
// (docs/ws_protocol.md) and the grid layers of GET /api/v1/maps/{id}/grid (README). All
// integers and floats are little-endian.

// 'DSB1', u32 opened listed, u32 closed listed, u32 opened not listed, u32 closed not
// listed, then the listed cell indices (y * width + x): opened, then closed. Null when the
// buffer is not one.
export function parseSearchBatch(buffer) {
  if (buffer.byteLength < 20) return null;
  const v = new DataView(buffer);
  if (magicOf(v) !== 'DSB1') return null;
  const o = v.getUint32(4, true), c = v.getUint32(8, true);
  if (buffer.byteLength < 20 + 4 * (o + c)) return null;
  const cells = new Uint32Array(buffer.slice(20, 20 + 4 * (o + c)));
  return { opened: cells.subarray(0, o), closed: cells.subarray(o), unlistedOpened: v.getUint32(12, true),
           unlistedClosed: v.getUint32(16, true) };
}

// 'DGRD' (the cells: 0 free, 100 occupied, 255 unknown) or 'DWID' (the roadway width in
// 5 cm steps, 255 not free), u32 version 1, u32 width, u32 height, f64 resolution, f64 origin
// x, f64 origin y, then a byte a cell from the bottom row up. Throws when the buffer is not
// the layer asked for.
export function parseGridLayer(buffer, magic) {
  const v = new DataView(buffer);
  if (buffer.byteLength < 40 || magicOf(v) !== magic || v.getUint32(4, true) !== 1) throw new Error(`not a ${magic} grid layer`);
  const width = v.getUint32(8, true), height = v.getUint32(12, true);
  if (buffer.byteLength !== 40 + width * height) throw new Error(`a ${magic} grid layer of ${width}x${height} cells has ${buffer.byteLength - 40} bytes`);
  return { width, height, resolution: v.getFloat64(16, true), origin: [v.getFloat64(24, true), v.getFloat64(32, true)],
           cells: new Uint8Array(buffer, 40) };
}

function magicOf(v) { return String.fromCharCode(v.getUint8(0), v.getUint8(1), v.getUint8(2), v.getUint8(3)); }
