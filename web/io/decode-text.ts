/**
 * A file's text: UTF-8, or UTF-16 (little or big endian) when it starts with a UTF-16 byte-order
 * mark, without the mark.
 *
 * @example
 * decodeText(await file.arrayBuffer());
 */
export function decodeText(bytes: ArrayBuffer): string {
  const b = new Uint8Array(bytes, 0, Math.min(2, bytes.byteLength));
  const enc = b[0] === 0xff && b[1] === 0xfe ? 'utf-16le' : b[0] === 0xfe && b[1] === 0xff ? 'utf-16be' : 'utf-8';
  return new TextDecoder(enc).decode(bytes).replace(/^\uFEFF/, '');
}
