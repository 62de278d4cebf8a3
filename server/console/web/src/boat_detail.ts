// A boat's detail: its charts over time (uncertainty, correction shifts, latencies) and its correction log.
import { getJson } from "./api";
import { TimeChart } from "./charts";
import { el, fixed, utcTime } from "./format";
import type { BoatDetail } from "./types";

const kRefresh_ms = 2000;

export class BoatDetailView {
  private boat: string | null = null;
  private timer = 0;
  private charts: TimeChart[] = [];

  constructor(private readonly element: HTMLElement) {}

  open(boat: string): void {
    this.close();
    this.boat = boat;
    this.element.hidden = false;
    this.element.replaceChildren(el("h2", `Boat ${boat}`), el("p", "loading…"));
    void this.refresh();
    this.timer = window.setInterval(() => void this.refresh(), kRefresh_ms);
  }

  close(): void {
    window.clearInterval(this.timer);
    for (const chart of this.charts) chart.destroy();
    this.charts = [];
    this.boat = null;
    this.element.hidden = true;
  }

  private async refresh(): Promise<void> {
    const boat = this.boat;
    if (!boat) return;
    let detail: BoatDetail;
    try {
      detail = await getJson<BoatDetail>(`api/boats/${encodeURIComponent(boat)}`);
    } catch (error) {
      this.element.querySelector(".error")?.remove();
      this.element.appendChild(el("p", String(error), { class: "error" }));
      return;
    }
    if (boat !== this.boat) return;
    if (this.charts.length === 0) this.build(boat);
    const t = detail.history.map((h) => h.utc_s);
    this.charts[0].setData(t, [detail.history.map((h) => h.sigma_xy_m)]);
    this.charts[1].setData(t, [detail.history.map((h) => (h.correction_shift_m !== null && h.correction_shift_m >= 0 ? h.correction_shift_m : null))]);
    this.charts[2].setData(t, [detail.history.map((h) => (h.correction_latency_ms !== null && h.correction_latency_ms >= 0 ? h.correction_latency_ms : null))]);
    this.renderLog(detail);
  }

  private build(boat: string): void {
    const close = el("button", "close", { class: "close" });
    close.addEventListener("click", () => this.close());
    const charts = el("div", undefined, { class: "charts" });
    this.element.replaceChildren(el("h2", `Boat ${boat}`), close, charts,
      el("h3", "Correction log"), el("table", undefined, { class: "log", "data-testid": "correction-log" }));
    this.charts = [
      new TimeChart(charts, "uncertainty σ [m]", [{ label: "σ x-y", colour: "#3498db" }]),
      new TimeChart(charts, "correction shift [m]", [{ label: "shift", colour: "#f1c40f" }]),
      new TimeChart(charts, "correction latency [ms]", [{ label: "latency", colour: "#2ecc71" }]),
    ];
  }

  private renderLog(detail: BoatDetail): void {
    const table = this.element.querySelector("table.log");
    if (!table) return;
    const head = "<tr><th>received</th><th>request</th><th>status</th><th>x, y [m]</th><th>fitness [m]</th><th>inliers</th><th>server [ms]</th><th>map</th><th>reason</th></tr>";
    table.innerHTML = `<thead>${head}</thead>`;
    const body = el("tbody");
    for (const c of [...detail.corrections].reverse()) {
      const tr = el("tr", undefined, { "data-status": c.status });
      const cells = [utcTime(c.utc_s), String(c.request_id), c.status,
        c.x_m === null || c.y_m === null ? "–" : `${c.x_m.toFixed(1)}, ${c.y_m.toFixed(1)}`,
        fixed(c.fitness_m, 3), fixed(c.inlier_ratio, 2), fixed(c.processing_ms, 0), String(c.map_version), c.reason];
      for (const text of cells) tr.appendChild(el("td", text));
      body.appendChild(tr);
    }
    table.appendChild(body);
  }
}
