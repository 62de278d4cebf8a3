// Alerts: the active ones as a banner over the page, and the list of every alert with its times.
import { getJson } from "./api";
import { el, utcTime } from "./format";
import type { Alert } from "./types";

export class AlertsView {
  constructor(private readonly banner: HTMLElement, private readonly list: HTMLElement) {}

  showActive(active: Alert[]): void {
    this.banner.hidden = active.length === 0;
    this.banner.replaceChildren(...active.map((a) => el("div", `${utcTime(a.raised_utc_s)}  ${a.message}`, { "data-kind": a.kind, "data-boat": a.boat })));
  }

  async loadLog(): Promise<void> {
    const alerts = await getJson<{ active: Alert[]; log: Alert[] }>("api/alerts");
    this.list.replaceChildren(...[...alerts.log].reverse().map((a) => {
      const cleared = a.cleared_utc_s ? ` (cleared ${utcTime(a.cleared_utc_s)})` : " (active)";
      return el("li", `${utcTime(a.raised_utc_s)} ${a.message}${cleared}`, { "data-kind": a.kind, class: a.cleared_utc_s ? "cleared" : "active" });
    }));
  }
}
