// The map's changes as the fleet sees them: the server's list of pending and persistent changes and the
// updates already applied, with their provenance (which boats, which days, how many votes).
import { age, el } from "./format";
import type { MapChange, MapChanges } from "./types";

function boxText(c: MapChange): string {
  const centre = [0, 1].map((a) => ((c.min_m[a] + c.max_m[a]) / 2).toFixed(1));
  const size = [0, 1, 2].map((a) => (c.max_m[a] - c.min_m[a] + c.voxel_m).toFixed(1));
  return `(${centre.join(", ")}) ${size.join(" × ")} m`;
}

function listText(shown: string[], count: number): string {
  return shown.join(", ") + (count > shown.length ? ` and ${count - shown.length} more` : "");
}

function evidenceText(c: MapChange): string {
  const votes = `${c.votes_changed} votes for, ${c.votes_same} against`;
  if (c.state !== "applied") return votes;
  const points = c.kind === "added" ? `${c.points_added ?? 0} points added` : `${c.points_removed ?? 0} points removed`;
  return `${points}; ${votes}; version ${c.map_version ?? "–"} at ${c.applied_utc ?? "–"}`;
}

export function renderMapChanges(element: HTMLElement, list: MapChanges): void {
  if (!list.from_server) {
    element.replaceChildren(el("p", "no change list from the server (it runs without --map-changes, or has not written one yet)"));
    return;
  }
  const s = list.scans;
  const summary = el("p", `map version ${list.map_version}: ${list.persistent} persistent, ${list.pending} pending, ${list.applied} applied; ` +
    `scans ${s.offered} offered, ${s.used} voted, ${s.ignored} not used, ${s.dropped} dropped (list ${age(list.age_s)} old, server ${list.server_id})`,
    { "data-testid": "map-changes-summary" });
  const table = el("table", undefined, { class: "log", "data-testid": "map-changes-table" });
  table.innerHTML = "<thead><tr><th>state</th><th>kind</th><th>voxels</th><th>where (centre, size)</th><th>boats</th><th>days</th>" +
    "<th>first seen</th><th>last seen</th><th>evidence</th></tr></thead>";
  const body = el("tbody");
  for (const c of list.changes) {
    const tr = el("tr", undefined, { "data-state": c.state, "data-kind": c.kind, "data-boats": String(c.boat_count), "data-days": String(c.day_count) });
    for (const text of [c.state, c.kind, `${c.voxels} of ${c.voxel_m} m`, boxText(c), listText(c.boats, c.boat_count), listText(c.days, c.day_count),
      c.first_seen_utc, c.last_seen_utc, evidenceText(c)])
      tr.appendChild(el("td", text));
    body.appendChild(tr);
  }
  table.appendChild(body);
  element.replaceChildren(summary, table);
}
