// Every test fails when anything it ran wrote to console.error (a three.js loader's "Couldn't
// load texture", a warning of ours, an unexpected exception logged and swallowed): the message
// is still printed, and the test that caused it is the one that fails. A test that means to
// provoke an error spies on console.error itself (vi.spyOn), which replaces this guard for it.
import { afterEach, beforeEach } from 'vitest';

const original = console.error;
let logged: string[] = [];

beforeEach(() => {
  logged = [];
  console.error = (...args: unknown[]) => {
    logged.push(args.map((a) => (a instanceof Error ? a.message : String(a))).join(' '));
    original(...args);
  };
});

afterEach(() => {
  console.error = original;
  if (logged.length > 0) throw new Error(`console.error was written ${logged.length} time(s) during the test:\n${logged.join('\n')}`);
});
