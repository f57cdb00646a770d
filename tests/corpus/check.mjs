// Runs corpus cases through the studio's own file inputs and checks what a user would: no page
// error, no hang, either a clean load or a message in the user's terms, the previous rig still
// working when a file is refused, every take intact, nothing drawn from non-finite numbers, no
// markup from a file executed.
//
//   const r = await runCase(page, errors, c);   // { name, ok, problems: [...], ms, message }

/** Raw exception text that must never reach a user. */
const RAW = /Cannot read propert|undefined|null \(reading|is not a function|is not defined|Invalid typed array|\[object Object\]|Maximum call stack|RangeError|TypeError|SyntaxError|Unexpected token|NaN|Offset is outside|out of bounds|unreachable|RuntimeError/;

export async function runCase(page, errors, c, timeoutMs = 20_000) {
  const t0 = Date.now();
  const problems = [];
  const before = await page.evaluate(() => {
    const b = window.blendface;
    b.clearMessage?.();
    return { settled: b.settled(), rig: b.rig()?.label ?? null, takes: b.takeHealth() };
  });
  const errorsBefore = errors.length;
  await page.setInputFiles(c.input === 'csv' ? '#csv-file' : '#rig-file', c.files);
  try {
    await page.waitForFunction((n) => window.blendface.settled() > n, before.settled, { timeout: timeoutMs, polling: 50 });
  } catch {
    problems.push(`no outcome within ${timeoutMs / 1000} s`);
  }
  // a question (a file with several animations): answer it as a user would
  if ((await page.evaluate(() => window.blendface.messageKind())) === 'ask') await page.click('.message-choices button:last-child');
  const after = await page.evaluate(() => {
    const b = window.blendface;
    return { message: b.message(), kind: b.messageKind(), rig: b.rig()?.label ?? null, finite: b.finite(), takes: b.takeHealth(), pwned: window.__pwned ?? null, names: b.names() };
  });
  if (errors.length > errorsBefore) problems.push(`page error: ${errors.slice(errorsBefore).join(' | ')}`);
  if (after.pwned !== null) problems.push(`markup from the file ran (${after.pwned})`);
  if (after.message && RAW.test(after.message)) problems.push(`raw error text: ${after.message.slice(0, 200)}`);
  if (after.finite === false) problems.push('the rig draws non-finite positions');
  if (after.rig === null) problems.push('no rig loaded');
  // the takes that were there are there, unchanged
  for (const t of before.takes) {
    const now = after.takes.find((x) => x.id === t.id);
    if (!now || now.frames !== t.frames) problems.push(`take ${t.id} lost or changed`);
  }
  for (const t of after.takes) if (!t.ok) problems.push(`take ${t.id} has non-finite numbers or times that do not increase`);
  const added = after.takes.length - before.takes.length;
  if (c.input === 'rig') {
    const loaded = after.rig !== before.rig || (after.message === '' && after.kind === '');
    if (!loaded && !after.message) problems.push('refused without a message');
    if (added < 0) problems.push('takes were removed');
  } else if (added === 0 && !after.message) problems.push('no take and no message');
  // whatever is loaded still poses: a weight change evaluates to finite positions
  const poses = await page.evaluate(() => { const b = window.blendface; const n = b.names(); if (!n.length) return true; b.set(n[0], 0.5); const f = b.finite(); b.set(n[0], 0); return f !== false; });
  if (!poses) problems.push('the loaded rig breaks when posed');
  return { name: c.name, input: c.input, ok: problems.length === 0, problems, ms: Date.now() - t0, message: after.message.slice(0, 240) };
}
