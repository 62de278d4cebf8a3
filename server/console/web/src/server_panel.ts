// The server panel: its state (uptime, map version, tiles and their memory, queue) and charts of answered /
// rejected / busy per second and latency p50 / p99.
import { getJson } from "./api";
import { TimeChart } from "./charts";
import { age, bytes, el, fixed } from "./format";
import type { ServerStatus } from "./types";

const kHistoryPoints = 600;

export class ServerPanel {
  private readonly rates: TimeChart;
  private readonly latency: TimeChart;
  private readonly t: number[] = [];
  private readonly answered: number[] = [];
  private readonly rejected: number[] = [];
  private readonly busy: number[] = [];
  private readonly p50: (number | null)[] = [];
  private readonly p99: (number | null)[] = [];

  constructor(private readonly element: HTMLElement, charts: HTMLElement) {
    this.rates = new TimeChart(charts, "requests [1/s]", [
      { label: "answered", colour: "#2ecc71" },
      { label: "rejected", colour: "#e74c3c" },
      { label: "busy", colour: "#e67e22" },
    ], 360, 130);
    this.latency = new TimeChart(charts, "latency [ms]", [
      { label: "p50", colour: "#3498db" },
      { label: "p99", colour: "#9b59b6" },
    ], 360, 130);
  }

  async loadHistory(): Promise<void> {
    const status = await getJson<ServerStatus>("api/server");
    for (const array of [this.t, this.answered, this.rejected, this.busy, this.p50, this.p99]) array.length = 0;
    for (const h of status.history ?? []) this.append(h.utc_s, h.answered_per_s, h.rejected_per_s, h.busy_per_s, h.latency_p50_ms, h.latency_p99_ms);
    this.update(status);
  }

  update(status: ServerStatus): void {
    const r = status.rates;
    if (r && r.utc_s !== this.t[this.t.length - 1])
      this.append(r.utc_s, r.answered_per_s, r.rejected_per_s, r.busy_per_s, status.latency_p50_ms ?? null, status.latency_p99_ms ?? null);
    this.rates.setData(this.t, [this.answered, this.rejected, this.busy]);
    this.latency.setData(this.t, [this.p50, this.p99]);
    if (!status.seen) {
      this.element.replaceChildren(el("p", "no server seen", { class: "bad" }));
      return;
    }
    const rows: [string, string][] = [
      ["server", status.server_id ?? "–"],
      ["status", age(status.status_age_s) + " ago"],
      ["uptime", age(status.uptime_s)],
      ["map version", String(status.map_version ?? "–")],
      ["tiles loaded", `${status.tiles_loaded ?? "–"} / ${status.tiles_total ?? "–"}`],
      ["tile memory", bytes(status.tile_memory_bytes)],
      ["workers, queue", `${status.workers ?? "–"}, ${status.queue_depth ?? "–"}`],
      ["answered / rejected / busy", `${status.requests_answered ?? 0} / ${status.requests_rejected ?? 0} / ${status.requests_busy ?? 0}`],
      ["throttled / wrong partition", `${status.uploads_throttled ?? 0} / ${status.samples_wrong_partition ?? 0}`],
      ["latency p50 / p99", `${fixed(status.latency_p50_ms, 0)} / ${fixed(status.latency_p99_ms, 0)} ms`],
      ["boats seen", String(status.boats_seen ?? "–")],
    ];
    const table = el("table", undefined, { class: "facts" });
    for (const [name, value] of rows) {
      const tr = el("tr");
      tr.append(el("th", name), el("td", value));
      table.appendChild(tr);
    }
    this.element.replaceChildren(table);
  }

  private append(t: number, answered: number, rejected: number, busy: number, p50: number | null, p99: number | null): void {
    this.t.push(t);
    this.answered.push(answered);
    this.rejected.push(rejected);
    this.busy.push(busy);
    this.p50.push(p50);
    this.p99.push(p99);
    if (this.t.length > kHistoryPoints)
      for (const array of [this.t, this.answered, this.rejected, this.busy, this.p50, this.p99]) array.shift();
  }
}
