// The map catalog: the tiles the server publishes with their versions and sizes, and the map's provenance.
import { bytes, el } from "./format";
import type { Tiles } from "./types";

export function renderCatalog(element: HTMLElement, tiles: Tiles): void {
  const summary = el("p", `map ${tiles.map_id || "–"}, version ${tiles.map_version}, ${tiles.tiles.length} tiles of ${tiles.tile_size_m} m` +
    (tiles.from_server ? "" : " (no catalog from the server yet)"));
  const parts: HTMLElement[] = [summary];
  const p = tiles.provenance;
  if (p) {
    const passes = p.passes.map((pass) => `${pass.scenario}/${pass.pass} (${pass.start_utc}, trajectory ${pass.trajectory.split("/").pop()}, ` +
      `water ${pass.water_level_m.toFixed(2)} m ${pass.water_level_source}, FIX ${(100 * pass.gnss_fixed).toFixed(0)} %)`);
    parts.push(el("p", `built ${p.built_utc}, band ${p.band_z_m[0].toFixed(2)}–${p.band_z_m[1].toFixed(2)} m; from ${passes.join("; ")}`));
  }
  const table = el("table", undefined, { class: "log", "data-testid": "catalog-table" });
  table.innerHTML = "<thead><tr><th>tile</th><th>version</th><th>points</th><th>PCD</th><th>.bt</th><th>PCD SHA-256</th></tr></thead>";
  const body = el("tbody");
  for (const t of tiles.tiles) {
    const tr = el("tr");
    for (const text of [`${t.ix}, ${t.iy}`, String(t.version), String(t.points), bytes(t.pcd_bytes), bytes(t.bt_bytes), t.pcd_sha256.substring(0, 12)])
      tr.appendChild(el("td", text));
    body.appendChild(tr);
  }
  table.appendChild(body);
  parts.push(table);
  element.replaceChildren(...parts);
}
