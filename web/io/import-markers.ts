/**
 * Opens a marker file by what it is: C3D (binary), TRC, or a marker CSV
 * (`frame,time,<label>_X,…`). Live Link Face CSVs are not marker files (`isMarkerCsv` tells them apart).
 *
 * @example
 * if (isMarkerFile(file.name) || isMarkerCsv(head)) take = await readMarkerFile(file);
 */
import { readC3d } from './read-c3d';
import { readTrc, readMarkerCsv } from './read-trc';
import { MarkerFileError, type MarkerTake } from '../mocap/marker-take';

export const isMarkerFile = (name: string) => /\.(c3d|trc)$/i.test(name);

/** Whether a CSV's first line is a marker CSV's header (a time column and <label>_X columns). */
export const isMarkerCsv = (firstLine: string) => /(^|[,;])\s*time\s*([,;]|$)/i.test(firstLine) && /_X\s*([,;]|$)/i.test(firstLine) && !/timecode/i.test(firstLine);

export async function readMarkerFile(file: File): Promise<MarkerTake> {
  if (/\.c3d$/i.test(file.name)) return readC3d(new Uint8Array(await file.arrayBuffer()), file.name);
  const text = await file.text();
  if (/\.trc$/i.test(file.name)) return readTrc(text, file.name);
  if (isMarkerCsv(text.slice(0, text.indexOf('\n') >>> 0))) return readMarkerCsv(text, file.name);
  throw new MarkerFileError(`"${file.name}" is not a marker file Blendface reads (C3D, TRC, or a CSV of frame,time,<label>_X,<label>_Y,<label>_Z)`);
}
