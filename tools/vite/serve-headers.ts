/**
 * A Vite plugin that serves HTTP headers by path, on the dev server and on `vite preview`, and
 * writes them as `_headers` (the file static hosts such as Netlify and Cloudflare Pages read).
 * `byPath` maps a path (`/*` for every path, else an exact path) to its headers; an exact path wins.
 *
 * @example
 * plugins: [serveHeaders({ '/*': SECURITY_HEADERS })]
 */
type Headers = Record<string, string>;
type Middlewares = { middlewares: { use(fn: (req: { url?: string }, res: { setHeader(k: string, v: string): void }, next: () => void) => void): void } };

export function serveHeaders(byPath: Record<string, Headers>) {
  const pick = (url = '/'): Headers => byPath[url.split('?')[0]] ?? byPath['/*'] ?? {};
  const use = (server: Middlewares): void => {
    server.middlewares.use((req, res, next) => {
      for (const [k, v] of Object.entries(pick(req.url))) res.setHeader(k, v);
      next();
    });
  };
  return {
    name: 'blendface-serve-headers',
    configureServer: use,
    configurePreviewServer: use,
    generateBundle(this: { emitFile(f: { type: 'asset'; fileName: string; source: string }): void }) {
      const block = ([path, h]: [string, Headers]) => `${path}\n${Object.entries(h).map(([k, v]) => `  ${k}: ${v}`).join('\n')}\n`;
      this.emitFile({ type: 'asset', fileName: '_headers', source: Object.entries(byPath).map(block).join('') });
    },
  };
}
