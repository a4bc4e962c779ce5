// Recording a session: MediaRecorder over canvas.captureStream(), into a WebM video. The canvas
// is captured as it is drawn (no extra render); chunks are collected every half second so a long
// recording does not sit in one encoder buffer.

/** Container/codec choices, first supported wins: VP8 before VP9, whose software encoder costs
 * far more CPU per frame (on a small machine it competes with rendering for the cores). */
export const RECORDING_TYPES = ['video/webm;codecs=vp8', 'video/webm;codecs=vp9', 'video/webm'] as const;

export interface RecorderOptions {
  /** Frames per second captured from the canvas (default 30). */
  fps?: number;
  /** Video bit rate, bits per second (default 6 Mbit/s: clean edges on the metaballs). */
  videoBitsPerSecond?: number;
}

/**
 * The supported WebM type to record with.
 * @throws Error when the browser has no MediaRecorder or records no WebM
 */
export function recordingMimeType(): string {
  if (typeof MediaRecorder === 'undefined') throw new Error('this browser has no MediaRecorder: recording is not available');
  const type = RECORDING_TYPES.find((t) => MediaRecorder.isTypeSupported(t));
  if (!type) throw new Error(`this browser cannot record WebM video (none of ${RECORDING_TYPES.join(', ')})`);
  return type;
}

/** Records one canvas; `start()`, then `stop()` gives the video. Reusable. */
export class CanvasRecorder {
  private recorder: MediaRecorder | null = null;
  private stream: MediaStream | null = null;
  private chunks: Blob[] = [];
  private startedAt = 0;
  private stoppedAfter = 0;
  /** The MIME type of the current or last recording. */
  mimeType = '';

  constructor(readonly canvas: HTMLCanvasElement, readonly options: RecorderOptions = {}) {}

  get recording(): boolean {
    return this.recorder !== null;
  }

  /** Seconds since `start()` (the final length after `stop()`). */
  get elapsed(): number {
    return this.recorder ? (performance.now() - this.startedAt) / 1000 : this.stoppedAfter;
  }

  /**
   * Starts recording (no-op when already recording).
   * @throws Error when the browser cannot record the canvas
   */
  start(): void {
    if (this.recorder) return;
    this.mimeType = recordingMimeType();
    if (typeof this.canvas.captureStream !== 'function') throw new Error('this browser cannot capture a canvas (no canvas.captureStream)');
    const stream = this.canvas.captureStream(this.options.fps ?? 30);
    const recorder = new MediaRecorder(stream, { mimeType: this.mimeType, videoBitsPerSecond: this.options.videoBitsPerSecond ?? 6_000_000 });
    this.chunks = [];
    recorder.ondataavailable = (e) => {
      if (e.data.size > 0) this.chunks.push(e.data);
    };
    recorder.start(500);
    this.stream = stream;
    this.recorder = recorder;
    this.startedAt = performance.now();
    this.stoppedAfter = 0;
  }

  /**
   * Stops and returns the video (type `video/webm…`).
   * @throws Error when not recording, or when the recorder fails
   */
  stop(): Promise<Blob> {
    const recorder = this.recorder;
    if (!recorder) return Promise.reject(new Error('not recording'));
    this.stoppedAfter = this.elapsed;
    this.recorder = null;
    return new Promise<Blob>((resolve, reject) => {
      recorder.onstop = () => {
        this.stream?.getTracks().forEach((t) => t.stop());
        this.stream = null;
        resolve(new Blob(this.chunks, { type: recorder.mimeType || this.mimeType }));
        this.chunks = [];
      };
      recorder.onerror = (e) => reject(new Error(`recording failed: ${(e as ErrorEvent).message ?? 'MediaRecorder error'}`));
      recorder.stop();
    });
  }

  /** Stops without keeping the video. */
  dispose(): void {
    if (this.recorder) void this.stop().catch(() => undefined);
  }
}

/** Elapsed time as `m:ss.s` for the recording indicator. */
export function formatElapsed(seconds: number): string {
  const m = Math.floor(seconds / 60);
  const s = seconds - 60 * m;
  return `${m}:${s.toFixed(1).padStart(4, '0')}`;
}
