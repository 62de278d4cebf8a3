// The fleet table: one row per boat, sortable by any column (click its header); a click on a row opens the
// boat's detail.
import { age, el, fixed, gnssName } from "./format";
import { modeColours } from "./map_view";
import type { BoatRow } from "./types";

interface Column {
  title: string;
  key: string;
  value: (row: BoatRow) => number | string;
  text: (row: BoatRow) => string;
}

const columns: Column[] = [
  { title: "boat", key: "boat", value: (r) => r.boat_id, text: (r) => r.boat_id },
  { title: "mode", key: "mode", value: (r) => r.mode ?? "", text: (r) => r.mode ?? "–" },
  { title: "GNSS", key: "gnss", value: (r) => r.gnss_quality ?? -1, text: (r) => gnssName(r.gnss_quality) },
  { title: "x, y [m]", key: "position", value: (r) => r.pose?.x_m ?? 0, text: (r) => (r.pose ? `${r.pose.x_m.toFixed(1)}, ${r.pose.y_m.toFixed(1)}` : "–") },
  { title: "σ [m]", key: "sigma", value: (r) => r.pose?.sigma_major_m ?? -1, text: (r) => fixed(r.pose?.sigma_major_m, 2) },
  { title: "speed [m/s]", key: "speed", value: (r) => r.speed_mps ?? -1, text: (r) => fixed(r.speed_mps, 1) },
  { title: "last correction", key: "correction_age", value: (r) => r.last_correction?.age_s ?? 1e9, text: (r) => age(r.last_correction?.age_s) },
  { title: "answer", key: "answer", value: (r) => r.last_answer ?? "", text: (r) => r.last_answer ?? "–" },
  { title: "latency [ms]", key: "latency", value: (r) => r.last_correction?.latency_ms ?? -1, text: (r) => fixed(r.last_correction?.latency_ms, 0) },
  { title: "shift [m]", key: "shift", value: (r) => r.last_correction?.shift_m ?? -1, text: (r) => fixed(r.last_correction?.shift_m, 2) },
  { title: "applied", key: "applied", value: (r) => r.corrections_applied ?? 0, text: (r) => String(r.corrections_applied ?? "–") },
  { title: "refused", key: "refused", value: (r) => r.corrections_refused ?? 0, text: (r) => String(r.corrections_refused ?? "–") },
  { title: "uploads", key: "uploads", value: (r) => r.uploads_sent ?? 0, text: (r) => String(r.uploads_sent ?? "–") },
  { title: "map version", key: "map_version", value: (r) => r.map_version ?? 0, text: (r) => (r.map_version ? String(r.map_version) : "–") },
  { title: "seen", key: "age", value: (r) => r.age_s, text: (r) => age(r.age_s) },
];

export class FleetTable {
  private readonly rows = new Map<string, BoatRow>();
  private sortKey = "boat";
  private ascending = true;

  constructor(private readonly table: HTMLTableElement, private readonly onSelect: (boat: string) => void) {
    this.renderHeader();
  }

  update(row: BoatRow): void {
    const previous = this.rows.get(row.boat_id);
    this.rows.set(row.boat_id, { ...previous, ...row, trail: undefined });
  }

  render(): void {
    const column = columns.find((c) => c.key === this.sortKey) ?? columns[0];
    const sorted = [...this.rows.values()].sort((a, b) => {
      const va = column.value(a), vb = column.value(b);
      const order = va < vb ? -1 : va > vb ? 1 : 0;
      return this.ascending ? order : -order;
    });
    const body = el("tbody");
    for (const row of sorted) {
      const tr = el("tr", undefined, { "data-boat": row.boat_id, "data-mode": row.mode ?? "" });
      if (row.pose) {
        tr.dataset.xM = row.pose.x_m.toFixed(2);
        tr.dataset.yM = row.pose.y_m.toFixed(2);
      }
      for (const c of columns) {
        const td = el("td", c.text(row), { "data-column": c.key });
        if (c.key === "mode" && row.mode) td.style.color = modeColours[row.mode];
        tr.appendChild(td);
      }
      tr.addEventListener("click", () => this.onSelect(row.boat_id));
      body.appendChild(tr);
    }
    this.table.tBodies[0]?.remove();
    this.table.appendChild(body);
  }

  private renderHeader(): void {
    const head = el("thead");
    const tr = el("tr");
    for (const c of columns) {
      const th = el("th", c.title, { "data-column": c.key, title: "sort" });
      th.addEventListener("click", () => {
        this.ascending = this.sortKey === c.key ? !this.ascending : true;
        this.sortKey = c.key;
        for (const other of Array.from(tr.children)) other.classList.remove("sorted", "descending");
        th.classList.add("sorted");
        if (!this.ascending) th.classList.add("descending");
        this.render();
      });
      tr.appendChild(th);
    }
    head.appendChild(tr);
    this.table.appendChild(head);
  }
}
