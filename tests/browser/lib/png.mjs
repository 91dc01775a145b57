// A small PNG decoder (8-bit greyscale/RGB/RGBA, non-interlaced: what Chromium's screenshots are), with
// node's zlib. decodePng(buffer) -> {width, height, rgba: Uint8Array}.
import zlib from 'node:zlib';

export function decodePng(buf) {
  const sig = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  sig.forEach((b, i) => { if (buf[i] !== b) throw new Error('not a PNG'); });
  let off = 8, width = 0, height = 0, depth = 0, type = 0, interlace = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), kind = buf.toString('latin1', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4); depth = data[8]; type = data[9]; interlace = data[12];
    } else if (kind === 'IDAT') idat.push(data);
    else if (kind === 'IEND') break;
    off += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[type];
  if (depth !== 8 || !channels || interlace) throw new Error(`PNG: unsupported depth ${depth}, type ${type}, interlace ${interlace}`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const cur = new Uint8Array(stride), prev = new Uint8Array(stride);
  const rgba = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? cur[x - channels] : 0, b = prev[x], c = x >= channels ? prev[x - channels] : 0;
      let v = line[x];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[x] = v & 0xff;
    }
    for (let x = 0; x < width; ++x) {
      const o = (y * width + x) * 4, i = x * channels;
      if (channels >= 3) { rgba[o] = cur[i]; rgba[o + 1] = cur[i + 1]; rgba[o + 2] = cur[i + 2]; rgba[o + 3] = channels === 4 ? cur[i + 3] : 255; }
      else { rgba[o] = rgba[o + 1] = rgba[o + 2] = cur[i]; rgba[o + 3] = channels === 2 ? cur[i + 1] : 255; }
    }
    prev.set(cur);
  }
  return { width, height, rgba };
}

// centroid of the pixels close to magenta (#ff00ff), or null
export function magentaCentroid(img) {
  let sx = 0, sy = 0, n = 0;
  const { width, height, rgba } = img;
  for (let y = 0; y < height; ++y)
    for (let x = 0; x < width; ++x) {
      const o = (y * width + x) * 4;
      if (rgba[o] > 190 && rgba[o + 1] < 90 && rgba[o + 2] > 190 && Math.abs(rgba[o] - rgba[o + 2]) < 40) { sx += x + 0.5; sy += y + 0.5; ++n; }
    }
  return n ? { x: sx / n, y: sy / n, n } : null;
}
