// Numbers and times as the console shows them.
export function fixed(value: number | null | undefined, digits: number, unit = ""): string {
  if (value === null || value === undefined || !Number.isFinite(value)) return "–";
  return `${value.toFixed(digits)}${unit}`;
}

export function age(seconds: number | null | undefined): string {
  if (seconds === null || seconds === undefined || seconds < 0) return "never";
  if (seconds < 120) return `${seconds.toFixed(1)} s`;
  if (seconds < 7200) return `${(seconds / 60).toFixed(1)} min`;
  return `${(seconds / 3600).toFixed(1)} h`;
}

export function utcTime(seconds: number | null | undefined): string {
  if (seconds === null || seconds === undefined) return "–";
  return new Date(seconds * 1000).toISOString().substring(11, 19);
}

export function bytes(count: number | undefined): string {
  if (count === undefined) return "–";
  if (count < 1024) return `${count} B`;
  if (count < 1024 * 1024) return `${(count / 1024).toFixed(1)} KiB`;
  return `${(count / 1024 / 1024).toFixed(1)} MiB`;
}

export function gnssName(quality: number | undefined): string {
  const names: Record<number, string> = { 0: "none", 1: "single", 2: "DGPS", 4: "RTK FIX", 5: "RTK FLOAT", 6: "dead reckoning" };
  return quality === undefined ? "–" : names[quality] ?? `quality ${quality}`;
}

/// Builds an element with text content and attributes.
export function el<K extends keyof HTMLElementTagNameMap>(tag: K, text?: string, attributes: Record<string, string> = {}): HTMLElementTagNameMap[K] {
  const element = document.createElement(tag);
  if (text !== undefined) element.textContent = text;
  for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, value);
  return element;
}
