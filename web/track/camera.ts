/**
 * The webcam: opens it into a video element with the reasons a user can act on when it cannot be
 * opened (`CameraError`), and closes it.
 *
 * @example
 * const stream = await openCamera(video); … closeCamera(stream);
 */
export class CameraError extends Error {}

/** Opens the camera (640×480 preferred) into `video` and starts it playing. Throws CameraError with a user-facing reason. */
export async function openCamera(video: HTMLVideoElement): Promise<MediaStream> {
  if (!navigator.mediaDevices?.getUserMedia) throw new CameraError('This browser gives no camera access here (it needs a secure page: https or localhost).');
  let stream: MediaStream;
  try {
    stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 } }, audio: false });
  } catch (e) {
    const name = (e as DOMException).name;
    if (name === 'NotAllowedError' || name === 'SecurityError') throw new CameraError('Camera access was denied. Allow the camera for this page (the icon in the address bar) and press Start camera again.');
    if (name === 'NotFoundError' || name === 'OverconstrainedError') throw new CameraError('No camera was found. Plug one in and press Start camera again.');
    if (name === 'NotReadableError') throw new CameraError('The camera is in use by another program.');
    throw new CameraError(`The camera could not be opened (${(e as Error).message}).`);
  }
  video.muted = true;
  video.playsInline = true;
  video.srcObject = stream;
  await video.play();
  return stream;
}

/** Stops every track of `stream` (the camera's light goes off). */
export function closeCamera(stream: MediaStream | null): void {
  stream?.getTracks().forEach((t) => t.stop());
}

/**
 * Calls `fn` once per new video frame (requestVideoFrameCallback, else once per animation frame)
 * until `running()` is false.
 */
export function eachVideoFrame(video: HTMLVideoElement, running: () => boolean, fn: () => void): void {
  const v = video as HTMLVideoElement & { requestVideoFrameCallback?: (cb: () => void) => void };
  const next = () => {
    if (!running()) return;
    fn();
    if (v.requestVideoFrameCallback) v.requestVideoFrameCallback(next); else requestAnimationFrame(next);
  };
  next();
}
