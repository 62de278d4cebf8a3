// The console's page: loads a snapshot from the API, then follows the WebSocket's live messages.
import "./style.css";
import { connectLive, getJson } from "./api";
import { AlertsView } from "./alerts";
import { BoatDetailView } from "./boat_detail";
import { renderCatalog } from "./catalog";
import { FleetTable } from "./fleet_table";
import { utcTime } from "./format";
import { renderMapChanges } from "./map_changes";
import { legend, MapView } from "./map_view";
import { ServerPanel } from "./server_panel";
import type { BoatRow, LiveMessage, MapChanges, Tiles } from "./types";

function byId<T extends HTMLElement>(id: string): T {
  const element = document.getElementById(id);
  if (!element) throw new Error(`the page has no #${id}`);
  return element as T;
}

const detail = new BoatDetailView(byId("detail"));
const select = (boat: string) => {
  detail.open(boat);
  map.centreOn(boat);
};
const map = new MapView(byId("map"), select);
const fleet = new FleetTable(byId<HTMLTableElement>("fleet"), select);
const server = new ServerPanel(byId("server"), byId("server-charts"));
const alerts = new AlertsView(byId("banner"), byId("alerts"));
const connection = byId("connection");
legend(byId("legend"));

// Frame and message costs, read by the console benchmark (tests/bench) through the browser.
const stats = { messages: 0, apply_ms: [] as number[], frame_ms: [] as number[] };
(window as unknown as { rivermapConsoleStats: typeof stats }).rivermapConsoleStats = stats;
let lastFrame = performance.now();
const onFrame = (now: number) => {
  stats.frame_ms.push(now - lastFrame);
  if (stats.frame_ms.length > 2000) stats.frame_ms.shift();
  lastFrame = now;
  window.requestAnimationFrame(onFrame);
};
window.requestAnimationFrame(onFrame);

function applyBoats(rows: BoatRow[]): void {
  for (const row of rows) {
    map.updateBoat(row);
    fleet.update(row);
  }
  fleet.render();
}

async function loadSnapshot(): Promise<void> {
  const [snapshot, tiles] = await Promise.all([getJson<{ boats: BoatRow[] }>("api/fleet"), getJson<Tiles>("api/tiles")]);
  map.showTiles(tiles);
  renderCatalog(byId("catalog"), tiles);
  applyBoats(snapshot.boats);
  map.fitBoats();
  await Promise.all([server.loadHistory(), alerts.loadLog(), loadMapChanges()]);
}

async function loadMapChanges(): Promise<void> {
  renderMapChanges(byId("map-changes"), await getJson<MapChanges>("api/map_changes"));
}

let activeAlerts = "";

function onLive(message: LiveMessage): void {
  const started = performance.now();
  applyBoats(message.boats);
  server.update(message.server);
  alerts.showActive(message.alerts);
  const active = message.alerts.map((a) => `${a.kind}/${a.boat}/${a.raised_utc_s}`).join(" ");
  if (active !== activeAlerts) void alerts.loadLog();  // an alert was raised or cleared: the list follows at once
  activeAlerts = active;
  byId("clock").textContent = `${utcTime(message.utc_s)} UTC`;
  stats.messages += 1;
  stats.apply_ms.push(performance.now() - started);
  if (stats.apply_ms.length > 2000) stats.apply_ms.shift();
}

connectLive(
  onLive,
  () => {
    connection.textContent = "live";
    connection.className = "connection live";
    void loadSnapshot();
  },
  () => {
    connection.textContent = "console unreachable: reconnecting";
    connection.className = "connection down";
  },
);
// The catalog, the map's changes and the alert log change rarely: a slow refresh rather than a push.
window.setInterval(() => {
  void alerts.loadLog();
  void loadMapChanges();
  void getJson<Tiles>("api/tiles").then((tiles) => {
    map.showTiles(tiles);
    renderCatalog(byId("catalog"), tiles);
  });
}, 5000);
