// The status line: one short text saying what the viewer is doing (the walk's step, phase,
// heading and head dip; the solver's progress while dragging; the last action). Texts are
// rebuilt only when a shown value changes, so a standing character allocates no strings.

import type { GaitState } from '../gait.js';
import type { SolveResult } from '../rig.js';
import type { Character } from '../character.js';
import type { ViewerCallbacks } from './callbacks.js';
import type { ViewerMode } from './settings.js';

export class StatusLine {
  /** The text shown now. */
  text = '';
  // The values behind the last walk and solver texts (NaN: none shown yet).
  private steps = NaN;
  private phase = '';
  private queued = false;
  private headingDegrees = NaN;
  private dip = NaN;
  private lastSolve: SolveResult | null = null;

  constructor(private readonly callbacks: ViewerCallbacks) {}

  /**
   * Shows `text` (the owner hears of it only when it changed); `announce`: also for the live
   * region (actions and loads; not the running walk and solver figures).
   */
  set(text: string, announce = true): void {
    if (announce) this.callbacks.onAnnounce?.(text);
    if (text === this.text) return;
    this.text = text;
    this.callbacks.onStatus?.(text);
    // Any other text in between: the next walk or solver frame writes its own again.
    this.steps = NaN;
    this.lastSolve = null;
  }

  /** What to do with a character just loaded in `mode`. */
  loaded(character: Character, mode: ViewerMode): void {
    const hint = mode === 'walk' ? (character.gait ? 'Space to step, hold W to walk' : 'no gait: switch to interactive mode') : mode === 'build' ? 'drag out from a ball to grow a bone' : 'drag a joint';
    this.set(`${character.name}: ${hint}`);
  }

  /** The walk this frame, read through `Gait.readState`. */
  walk(s: GaitState): void {
    const queued = s.pending > 0;
    const headingDegrees = Math.round((s.heading * 180) / Math.PI);
    const dip = Math.max(0, s.maxDip);
    if (s.steps === this.steps && s.phase === this.phase && queued === this.queued && headingDegrees === this.headingDegrees && dip === this.dip) return;
    this.set(`step ${s.steps} · ${s.phase}${queued ? ' (+1 queued)' : ''} · heading ${headingDegrees}° · head dip ${(dip * 1000).toFixed(2)} mm`, false);
    this.steps = s.steps;
    this.phase = s.phase;
    this.queued = queued;
    this.headingDegrees = headingDegrees;
    this.dip = dip;
  }

  /**
   * The last interactive solve (each solve is a new result; an idle rig repeats the last);
   * `settled`: it has stopped short of its goals (IkStep.settled), shown as out of reach.
   */
  solve(s: SolveResult, settled = false): void {
    if (s === this.lastSolve) return;
    if (settled) this.set(`out of reach: stopped ${(s.error * 1000).toFixed(1)} mm short of the target (the chain and its limits hold it)`, false);
    else this.set(`solver: ${s.status === 'maxSteps' ? 'moving' : s.status} · error ${(s.error * 1000).toFixed(1)} mm · ${s.steps} steps`, false);
    this.lastSolve = s;
  }
}
