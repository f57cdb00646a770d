/**
 * Makes a DOM element with properties (and `dataset` entries) and children: the panels' one helper.
 *
 * @example
 * el('button', { id: 'play', textContent: '▶ Play', dataset: { takeId: 'x' } }, icon);
 */
export function el<K extends keyof HTMLElementTagNameMap>(tag: K, props: Record<string, unknown> & { dataset?: Record<string, string> } = {}, ...kids: (Node | string)[]): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  const { dataset, ...rest } = props;
  Object.assign(e, rest);
  if (dataset) Object.assign(e.dataset, dataset);
  e.append(...kids);
  return e;
}
