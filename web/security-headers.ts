/**
 * The HTTP headers the studio is served with (dev server, `vite preview`, and `dist/_headers` for
 * static hosts that read it). Cross-origin isolation for Wasm threads, and a content security
 * policy: scripts, workers, Wasm, connections and images from the studio's own origin only
 * (`blob:`/`data:` for the files a user opens, which are read in the page), so neither the studio
 * nor a file it opens can contact another host.
 *
 * @example
 * res.setHeader('Content-Security-Policy', SECURITY_HEADERS['Content-Security-Policy']);
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "connect-src 'self' blob: data:",
  "img-src 'self' blob: data:",
  "media-src 'self' blob: mediastream:",
  // lil-gui and three.js add style elements and attributes
  "style-src 'self' 'unsafe-inline'",
  "font-src 'self' data:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
  "frame-ancestors 'none'",
].join('; ');

export const SECURITY_HEADERS: Record<string, string> = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
  'Content-Security-Policy': CONTENT_SECURITY_POLICY,
  'X-Content-Type-Options': 'nosniff',
  'Referrer-Policy': 'no-referrer',
};
