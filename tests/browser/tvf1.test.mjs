// The TVF1 decoder (web/src/tvf1.js) on a buffer written byte by byte here, and its refusals.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { decodeTVF1, encodeTVF1 } from '../../web/src/tvf1.js';

// A container with "t" f64 [2] = (0.5, 1.25) and "p" f32 [2,3] = 1..6 and "k" i32 [1] = -7, built by hand.
function handBuilt() {
  const json = JSON.stringify({
    type: 'frame', t: 1.25,
    arrays: [
      { name: 't', dtype: 'f64', shape: [2], offset: 0 },   // offsets patched below
      { name: 'p', dtype: 'f32', shape: [2, 3], offset: 0 },
      { name: 'k', dtype: 'i32', shape: [1], offset: 0 },
    ],
  });
  // fixed-width offsets: pad the JSON to a length we know, then write offsets of 3 digits
  const placeholder = json.replace(/"offset":0/g, '"offset":000');
  const J = placeholder.length;
  const start = Math.ceil((12 + J) / 8) * 8;
  const offT = start, offP = offT + 16, offK = offP + 24;
  const text = placeholder
    .replace('"offset":000', `"offset":${String(offT).padStart(3, '0').replace(/^0+/, m => ' '.repeat(m.length))}`)
    .replace('"offset":000', `"offset":${String(offP).padStart(3, ' ')}`)
    .replace('"offset":000', `"offset":${String(offK).padStart(3, ' ')}`);
  assert.equal(text.length, J);
  const total = offK + 8;
  const buf = new ArrayBuffer(total);
  const u8 = new Uint8Array(buf);
  u8[0] = 0x54; u8[1] = 0x56; u8[2] = 0x46; u8[3] = 0x31;           // "TVF1"
  u8[4] = 1; u8[5] = 0; u8[6] = 0; u8[7] = 0;                        // version 1, little-endian
  u8[8] = J & 0xff; u8[9] = (J >> 8) & 0xff; u8[10] = 0; u8[11] = 0; // JSON length
  for (let i = 0; i < J; ++i) u8[12 + i] = text.charCodeAt(i);      // ASCII JSON
  // 0.5 as an IEEE double, little-endian: 00 00 00 00 00 00 e0 3f; 1.25: 00 .. 00 f4 3f
  u8.set([0, 0, 0, 0, 0, 0, 0xe0, 0x3f], offT);
  u8.set([0, 0, 0, 0, 0, 0, 0xf4, 0x3f], offT + 8);
  // 1..6 as floats: 1 = 00 00 80 3f, 2 = 00 00 00 40, 3 = 00 00 40 40, 4 = 00 00 80 40, 5 = 00 00 a0 40, 6 = 00 00 c0 40
  const f = [[0x80, 0x3f], [0x00, 0x40], [0x40, 0x40], [0x80, 0x40], [0xa0, 0x40], [0xc0, 0x40]];
  f.forEach(([a, b], i) => u8.set([0, 0, a, b], offP + 4 * i));
  u8.set([0xf9, 0xff, 0xff, 0xff], offK);                            // -7
  return { buf, offT };
}

test('decodes a hand-written container', () => {
  const { buf } = handBuilt();
  const { header, arrays } = decodeTVF1(buf);
  assert.equal(header.type, 'frame');
  assert.equal(header.t, 1.25);
  assert.deepEqual(arrays.t.shape, [2]);
  assert.deepEqual(Array.from(arrays.t.data), [0.5, 1.25]);
  assert.ok(arrays.t.data instanceof Float64Array);
  assert.deepEqual(arrays.p.shape, [2, 3]);
  assert.deepEqual(Array.from(arrays.p.data), [1, 2, 3, 4, 5, 6]);
  assert.ok(arrays.p.data instanceof Float32Array);
  assert.deepEqual(Array.from(arrays.k.data), [-7]);
});

test('decodes from a view at an unaligned byte offset (copies)', () => {
  const { buf } = handBuilt();
  const big = new Uint8Array(buf.byteLength + 3);
  big.set(new Uint8Array(buf), 3);
  const { arrays } = decodeTVF1(big.subarray(3));
  assert.deepEqual(Array.from(arrays.t.data), [0.5, 1.25]);
  assert.deepEqual(Array.from(arrays.p.data), [1, 2, 3, 4, 5, 6]);
  assert.deepEqual(Array.from(arrays.k.data), [-7]);
});

test('the encoder writes what the decoder reads, NaN included', () => {
  const buf = encodeTVF1({ type: 'x' }, [
    { name: 'a', dtype: 'f32', shape: [3], data: Float32Array.from([1, NaN, -2.5]) },
    { name: 'b', dtype: 'f64', shape: [1], data: Float64Array.from([Math.PI]) },
  ]);
  const { header, arrays } = decodeTVF1(buf);
  assert.equal(header.type, 'x');
  for (const a of header.arrays) assert.equal(a.offset % 8, 0);
  assert.deepEqual(Array.from(arrays.a.data), [1, NaN, -2.5]);
  assert.equal(arrays.b.data[0], Math.PI);
});

test('refuses bad containers with a message', () => {
  const { buf, offT } = handBuilt();
  const bad = new Uint8Array(buf.slice(0));
  bad[0] = 0x58;
  assert.throws(() => decodeTVF1(bad), /bad magic "XVF1"/);
  const v2 = new Uint8Array(buf.slice(0)); v2[4] = 2;
  assert.throws(() => decodeTVF1(v2), /version 2/);
  assert.throws(() => decodeTVF1(new Uint8Array(5)), /shorter than the 12-byte header/);
  const long = new Uint8Array(buf.slice(0)); long[9] = 0x7f;
  assert.throws(() => decodeTVF1(long), /runs past the buffer/);
  assert.throws(() => decodeTVF1(buf.slice(0, offT + 8)), /array t: 2 x 8 bytes at \d+ run past the buffer/);
  assert.throws(() => decodeTVF1('TVF1'), /not a binary buffer/);
});
