/**
 * Bytes to and from base64 (data URIs, compact JSON), in chunks so large buffers do not overflow
 * the argument list of `String.fromCharCode`.
 *
 * @example
 * const s = bytesToBase64(new Uint8Array(f32.buffer)); // 'AACAPw…'
 * const bytes = base64ToBytes(s);
 */
export function bytesToBase64(u: Uint8Array): string {
  let s = '';
  for (let i = 0; i < u.length; i += 0x8000) s += String.fromCharCode(...u.subarray(i, i + 0x8000));
  return btoa(s);
}

/** The bytes of a base64 string (`bytesToBase64`'s inverse). */
export function base64ToBytes(s: string): Uint8Array {
  return Uint8Array.from(atob(s), (c) => c.charCodeAt(0));
}
