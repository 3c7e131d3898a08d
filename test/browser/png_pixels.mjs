// Pixels of a PNG as Node's zlib can give them: 8-bit greyscale, RGB or RGBA, not interlaced
// (what Chromium's screenshots are), enough to tell a drawn canvas from a blank one.
import { inflateSync } from 'node:zlib';

/// {width, height, channels, data: Uint8Array of rows without filter bytes}.
export function decodePng(buffer) {
  let offset = 8;
  let width = 0, height = 0, colourType = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('latin1', offset + 4, offset + 8);
    const body = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error('only 8-bit, non-interlaced PNGs');
      colourType = body[9];
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    offset += 12 + length;
  }
  const channels = { 0: 1, 2: 3, 6: 4 }[colourType];
  if (!channels) throw new Error(`PNG colour type ${colourType} is not read here`);
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels, data = new Uint8Array(stride * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? data[y * stride + x - channels] : 0;
      const b = y > 0 ? data[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? data[(y - 1) * stride + x - channels] : 0;
      let predicted = 0;
      if (filter === 1) predicted = a;
      else if (filter === 2) predicted = b;
      else if (filter === 3) predicted = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        predicted = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      data[y * stride + x] = (row[x] + predicted) & 0xff;
    }
  }
  return { width, height, channels, data };
}

/// Share of the pixels whose colour differs (by more than `tolerance` summed over R, G, B) from
/// the top left pixel's: the background of a canvas.
export function differingShare(png, tolerance = 30) {
  const { data, channels } = decodePng(png);
  const colour = (i) => (channels === 1 ? [data[i], data[i], data[i]] : [data[i], data[i + 1], data[i + 2]]);
  const background = colour(0);
  let differing = 0;
  const pixels = data.length / channels;
  for (let i = 0; i < data.length; i += channels) {
    const [r, g, b] = colour(i);
    if (Math.abs(r - background[0]) + Math.abs(g - background[1]) + Math.abs(b - background[2]) > tolerance) ++differing;
  }
  return differing / pixels;
}
