// TVF1: the viewer's binary frame container (docs/viewer_protocol.md; little-endian).
//   bytes 0..3 "TVF1"; u32 version = 1; u32 json_length J; J bytes of UTF-8 JSON; zero padding to a multiple
//   of 8; the arrays back to back, each at a multiple of 8 bytes from the buffer start.
//   JSON: {"arrays": [{"name", "dtype": "f32"|"f64"|"i32", "shape": [..], "offset"}], ...extra keys}
// decodeTVF1 returns {header, arrays: {name: {data: TypedArray (a view, no copy when aligned), shape}}}, or
// throws an Error naming what is wrong (bad magic, version, lengths, an array outside the buffer).

const DTYPES = { f32: [Float32Array, 4], f64: [Float64Array, 8], i32: [Int32Array, 4] };

export function decodeTVF1(buffer) {
  let bytes;
  if (buffer instanceof ArrayBuffer) bytes = new Uint8Array(buffer);
  else if (ArrayBuffer.isView(buffer)) bytes = new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
  else throw new Error('TVF1: not a binary buffer');
  if (bytes.byteLength < 12) throw new Error(`TVF1: ${bytes.byteLength} bytes, shorter than the 12-byte header`);
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const magic = String.fromCharCode(bytes[0], bytes[1], bytes[2], bytes[3]);
  if (magic !== 'TVF1') throw new Error(`TVF1: bad magic ${JSON.stringify(magic)}`);
  const version = dv.getUint32(4, true);
  if (version !== 1) throw new Error(`TVF1: version ${version}, this viewer reads version 1`);
  const jsonLength = dv.getUint32(8, true);
  if (12 + jsonLength > bytes.byteLength) throw new Error(`TVF1: JSON length ${jsonLength} runs past the buffer`);
  const header = JSON.parse(new TextDecoder('utf-8').decode(bytes.subarray(12, 12 + jsonLength)));
  if (!header || !Array.isArray(header.arrays)) throw new Error('TVF1: the JSON has no "arrays" list');
  const arrays = {};
  for (const a of header.arrays) {
    const dt = DTYPES[a.dtype];
    if (!dt) throw new Error(`TVF1: array ${a.name}: unknown dtype ${a.dtype}`);
    const [Ctor, size] = dt;
    const shape = (a.shape || []).map(Number);
    const count = shape.reduce((p, n) => p * n, 1);
    const offset = Number(a.offset);
    if (!(offset >= 0) || offset % 8 !== 0) throw new Error(`TVF1: array ${a.name}: offset ${a.offset} is not a multiple of 8`);
    if (offset + count * size > bytes.byteLength)
      throw new Error(`TVF1: array ${a.name}: ${count} x ${size} bytes at ${offset} run past the buffer (${bytes.byteLength})`);
    let data;
    const abs = bytes.byteOffset + offset;
    if (abs % size === 0) {
      data = new Ctor(bytes.buffer, abs, count);
    } else { // an unaligned view (a buffer sliced from a larger one): copy, little-endian
      data = new Ctor(count);
      for (let i = 0; i < count; ++i) {
        const o = offset + i * size;
        data[i] = a.dtype === 'f32' ? dv.getFloat32(o, true) : a.dtype === 'f64' ? dv.getFloat64(o, true) : dv.getInt32(o, true);
      }
    }
    arrays[a.name] = { data, shape };
  }
  return { header, arrays };
}

// encodeTVF1(extra, [{name, dtype, shape, data}]) -> ArrayBuffer: the same container (the tests' dev server and
// the benchmark use it; the C++ server writes its own).
export function encodeTVF1(extra, list) {
  const specs = [];
  let jsonBytes;
  let offset = 0;
  // the offsets depend on the JSON's length, which depends on the offsets: iterate until stable
  for (let iter = 0; iter < 4; ++iter) {
    const start = Math.ceil((12 + (jsonBytes ? jsonBytes.length : 0)) / 8) * 8;
    offset = start;
    specs.length = 0;
    for (const a of list) {
      const size = DTYPES[a.dtype][1];
      specs.push({ name: a.name, dtype: a.dtype, shape: a.shape, offset });
      offset += Math.ceil((a.data.length * size) / 8) * 8;
    }
    const next = new TextEncoder().encode(JSON.stringify({ ...extra, arrays: specs }));
    if (jsonBytes && next.length === jsonBytes.length) { jsonBytes = next; break; }
    jsonBytes = next;
  }
  const buf = new ArrayBuffer(offset);
  const bytes = new Uint8Array(buf);
  bytes.set([0x54, 0x56, 0x46, 0x31]);
  const dv = new DataView(buf);
  dv.setUint32(4, 1, true);
  dv.setUint32(8, jsonBytes.length, true);
  bytes.set(jsonBytes, 12);
  list.forEach((a, i) => {
    const Ctor = DTYPES[a.dtype][0];
    new Ctor(buf, specs[i].offset, a.data.length).set(a.data);
  });
  return buf;
}

export function base64ToBytes(b64) {
  const bin = atob(b64.replace(/\s+/g, ''));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}
