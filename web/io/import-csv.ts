/**
 * Imports a Live Link Face CSV in a worker (`csv-worker.ts`), with progress; resolves with the take
 * and the report, or rejects with a `CsvError` saying what is wrong.
 *
 * @example
 * const { take, report } = await importCsvFile(file, (p) => bar.value = p);
 */
import { CsvError, type CsvReport } from './llf-csv';
import { newTakeId, type Take } from '../record/take';

export function importCsvFile(file: File, onProgress: (fraction: number) => void = () => {}): Promise<{ take: Take; report: CsvReport }> {
  const worker = new Worker(new URL('./csv-worker.ts', import.meta.url), { type: 'module' });
  return new Promise<{ take: Take; report: CsvReport }>((resolve, reject) => {
    worker.onmessage = (e) => {
      const m = e.data;
      if (m.type === 'progress') onProgress(m.fraction);
      // a fresh id on this side: ids made in separate workers could meet
      else if (m.type === 'done') resolve({ take: { ...m.take, id: newTakeId() }, report: m.report });
      else reject(new CsvError(m.message));
    };
    worker.onerror = () => reject(new CsvError(`"${file.name}" could not be read (the reader stopped)`));
    worker.postMessage({ file });
  }).finally(() => worker.terminate());
}
