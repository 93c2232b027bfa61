// Rewrites a WebAssembly module's relaxed multiply-adds from the relaxed-SIMD proposal's
// early encoding to the standard one, in place:
//   node wasm/relaxed_madd.mjs MODULE.wasm
// Debian's Emscripten 3.1.6 (LLVM 14) writes f32x4 fused multiply-add as 0xfd 0xaf 0x01,
// an opcode that browsers and Node never shipped; the standard f32x4.relaxed_madd, with
// the same operands (a * b + c), is 0xfd 0x85 0x02. Both are three bytes, so only those
// bytes change. The code section is decoded instruction by instruction, so that bytes
// of the same value inside an immediate (a constant, an offset) are left alone.
import fs from 'node:fs';
import { pathToFileURL } from 'node:url';

const EARLY_MADD = 0xaf;
const STANDARD_MADD = 0x105;

class Reader {
  constructor(bytes, pos, end) {
    this.bytes = bytes;
    this.pos = pos;
    this.end = end;
  }

  byte() {
    if (this.pos >= this.end) throw new Error(`the module ends inside an instruction (byte ${this.pos})`);
    return this.bytes[this.pos++];
  }

  skip(n) {
    if (this.pos + n > this.end) throw new Error(`the module ends inside an immediate (byte ${this.pos})`);
    this.pos += n;
  }

  // An unsigned or signed LEB128 number (up to 64 bits; only u32 values are returned exactly).
  leb() {
    let value = 0;
    let scale = 1;
    for (let i = 0; i < 10; ++i) {
      const b = this.byte();
      value += (b & 0x7f) * scale;
      scale *= 128;
      if (!(b & 0x80)) return value;
    }
    throw new Error(`a number longer than 10 bytes at byte ${this.pos}`);
  }

  memarg() {
    const align = this.leb();
    if (align & 0x40) this.leb(); // multi-memory: a memory index follows
    this.leb();
  }

  blocktype() {
    const b = this.bytes[this.pos];
    if (b === 0x40 || (b >= 0x6f && b <= 0x7f)) this.skip(1);
    else this.leb(); // a type index (s33)
  }
}

// The immediates of the instruction whose opcode was just read.
function skipImmediates(r, op, onSimd) {
  if (op === 0x02 || op === 0x03 || op === 0x04 || op === 0x06) return r.blocktype();
  if ([0x07, 0x08, 0x09, 0x0c, 0x0d, 0x10, 0x12, 0x18, 0xd2].includes(op)) return r.leb();
  if (op >= 0x20 && op <= 0x26) return r.leb(); // locals, globals, table.get/set
  if (op === 0x0e) {
    for (let n = r.leb(); n > 0; --n) r.leb();
    return r.leb();
  }
  if (op === 0x11 || op === 0x13) return (r.leb(), r.leb());
  if (op === 0x1c) return r.skip(r.leb());
  if (op >= 0x28 && op <= 0x3e) return r.memarg();
  if (op === 0x3f || op === 0x40 || op === 0xd0) return r.skip(1);
  if (op === 0x41 || op === 0x42) return r.leb();
  if (op === 0x43) return r.skip(4);
  if (op === 0x44) return r.skip(8);
  if (op === 0xfc) {
    const sub = r.leb();
    if (sub <= 7) return undefined; // saturating conversions
    if (sub === 8 || sub === 10 || sub === 12 || sub === 14) return (r.leb(), r.leb());
    if (sub <= 17) return r.leb();
    throw new Error(`unknown instruction 0xfc ${sub} at byte ${r.pos}`);
  }
  if (op === 0xfd) {
    const start = r.pos;
    const sub = r.leb();
    onSimd(sub, start, r.pos);
    if (sub <= 11 || sub === 92 || sub === 93) return r.memarg();
    if (sub === 12 || sub === 13) return r.skip(16);
    if (sub >= 21 && sub <= 34) return r.skip(1);
    if (sub >= 84 && sub <= 91) return (r.memarg(), r.skip(1));
    return undefined;
  }
  if (op === 0xfe) {
    const sub = r.leb();
    if (sub === 0x03) return r.skip(1); // atomic.fence
    return r.memarg();
  }
  const plain = op <= 0x01 || op === 0x05 || op === 0x0b || op === 0x0f || op === 0x19 || op === 0x1a ||
    op === 0x1b || (op >= 0x45 && op <= 0xc4) || op === 0xd1;
  if (!plain) throw new Error(`unknown opcode 0x${op.toString(16)} at byte ${r.pos - 1}`);
  return undefined;
}

// Rewrites `bytes` (a Uint8Array) in place; returns how many multiply-adds it rewrote and
// how many were in the standard encoding already.
export function rewriteRelaxedMadd(bytes) {
  const magic = [0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00];
  if (bytes.length < 8 || magic.some((b, i) => bytes[i] !== b)) throw new Error('not a WebAssembly module (version 1)');
  let rewritten = 0;
  let standard = 0;
  const top = new Reader(bytes, 8, bytes.length);
  while (top.pos < bytes.length) {
    const id = top.byte();
    const size = top.leb();
    const end = top.pos + size;
    if (end > bytes.length) throw new Error(`section ${id} runs past the end of the module`);
    if (id === 10) {
      const r = new Reader(bytes, top.pos, end);
      for (let n = r.leb(); n > 0; --n) {
        const bodySize = r.leb();
        const body = new Reader(bytes, r.pos, r.pos + bodySize);
        for (let groups = body.leb(); groups > 0; --groups) (body.leb(), body.skip(1)); // locals
        while (body.pos < body.end) {
          skipImmediates(body, body.byte(), (sub, start, after) => {
            if (sub === STANDARD_MADD) standard += 1;
            if (sub !== EARLY_MADD) return;
            if (after - start !== 2) throw new Error(`an over-long SIMD opcode at byte ${start}`);
            bytes[start] = 0x80 | (STANDARD_MADD & 0x7f);
            bytes[start + 1] = STANDARD_MADD >> 7;
            rewritten += 1;
          });
        }
        r.pos = body.end;
      }
    }
    top.pos = end;
  }
  return { rewritten, standard };
}

// Run as a command (the URL comparison holds for paths with spaces too).
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const file = process.argv[2];
  if (!file) {
    console.error('usage: node wasm/relaxed_madd.mjs MODULE.wasm');
    process.exit(2);
  }
  let done = false; // the module is in the standard encoding (rewritten now or before)
  try {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const { rewritten, standard } = rewriteRelaxedMadd(bytes);
    done = rewritten === 0 && standard > 0;
    if (done) throw new Error(`its ${standard} multiply-adds are in the standard encoding already`);
    if (rewritten === 0) throw new Error('it has no relaxed multiply-add: was it built with -mrelaxed-simd?');
    fs.writeFileSync(file, bytes);
    console.log(`${file}: ${rewritten} multiply-adds in the standard encoding (f32x4.relaxed_madd)`);
  } catch (e) {
    console.error(`relaxed_madd: ${file}: ${e.message}`);
    // A module left in the early encoding would pass for built; without it the build
    // fails, and links again next time.
    if (!done) fs.rmSync(file, { force: true });
    process.exit(1);
  }
}
