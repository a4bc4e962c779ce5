// Sharing by link: the character and its pose (a session without keyframes) compressed with
// deflate-raw (CompressionStream) and written base64url into the URL's hash, `#s=…`; a link
// longer than `MAX_LINK_CHARS` is not made (the caller downloads the file instead). Reading a
// link says what is wrong with a broken one.

import type { SessionState } from './history.js';
import { sessionFromJson, sessionToJson } from './session-file.js';

/** The hash parameter of a shared session. */
export const SHARE_PARAM = 's';
/** The longest link made (8 KB: far within what browsers and chat programs keep). */
export const MAX_LINK_CHARS = 8192;

async function through(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Blob([bytes as Uint8Array<ArrayBuffer>]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new Error('it has characters that base64url does not use');
  const b = atob(text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4));
  return Uint8Array.from(b, (c) => c.charCodeAt(0));
}

/** The hash (`#s=…`) carrying `state`'s character and pose. */
export async function shareHash(state: SessionState): Promise<string> {
  const bytes = await through(new TextEncoder().encode(sessionToJson(state, { keyframes: false })), new CompressionStream('deflate-raw'));
  return `#${SHARE_PARAM}=${toBase64Url(bytes)}`;
}

/**
 * A link to `page` (its hash replaced) carrying `state`'s character and pose, or null when it
 * would be longer than `maxChars`.
 */
export async function shareLink(state: SessionState, page: string | URL, maxChars = MAX_LINK_CHARS): Promise<{ url: string } | { tooLong: number }> {
  const url = new URL(page);
  url.hash = await shareHash(state);
  return url.href.length <= maxChars ? { url: url.href } : { tooLong: url.href.length };
}

/** The encoded session of a hash (`#s=…`), or null when the hash carries none. */
export function sharedPayload(hash: string): string | null {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  return params.get(SHARE_PARAM);
}

/**
 * The state a share hash carries.
 * @throws Error saying what is wrong with the link (not base64url, not compressed, not a session)
 */
export async function readShared(payload: string): Promise<SessionState> {
  if (payload.length > 4 * MAX_LINK_CHARS) throw new Error(`it is too long (${payload.length} characters)`);
  const packed = fromBase64Url(payload);
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(await through(packed, new DecompressionStream('deflate-raw')));
  } catch {
    throw new Error('it is cut short or damaged (it does not decompress)');
  }
  return sessionFromJson(text);
}
