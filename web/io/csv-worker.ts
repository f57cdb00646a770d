/**
 * Reads a Live Link Face CSV off the main thread (a long take must not freeze the studio): the
 * worker decodes the file, parses it with `parseLiveLinkCsv`, posts progress, then the take.
 */
import { CsvError, parseLiveLinkCsv } from './llf-csv';
import { decodeText } from './decode-text';

self.onmessage = async (e: MessageEvent<{ file: File }>) => {
  const { file } = e.data;
  try {
    const text = decodeText(await file.arrayBuffer());
    const r = parseLiveLinkCsv(text, file.name, { onProgress: (p) => self.postMessage({ type: 'progress', fraction: p }) });
    self.postMessage({ type: 'done', take: r.take, report: r.report });
  } catch (err) {
    const csv = err instanceof CsvError;
    const size = err instanceof RangeError ? `it is too large to read in this browser (${(file.size / 1e6).toFixed(0)} MB)` : `it could not be read as a Live Link Face CSV`;
    self.postMessage({ type: 'error', message: csv ? (err as Error).message : `"${file.name}": ${size}` });
  }
};
