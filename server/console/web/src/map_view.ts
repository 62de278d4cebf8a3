// The river map in the map frame (Leaflet with CRS.Simple: one unit is one metre, lat = map y, lng = map x):
// the base map's tiles from above, and each boat with its heading, its trail and its 2-sigma ellipse, coloured
// by how it is placed.
import L from "leaflet";
import "leaflet/dist/leaflet.css";
import type { BoatRow, Mode, Tiles } from "./types";

export const modeColours: Record<Mode, string> = {
  fix: "#2ecc71",
  float: "#f1c40f",
  odometry: "#3498db",
  "gnss-only": "#e67e22",
  initializing: "#95a5a6",
  lost: "#e74c3c",
};

const kEllipseSigmas = 2;
const kTrailPoints = 600;

interface BoatLayers {
  marker: L.Marker;
  trail: L.Polyline;
  ellipse: L.Polygon;
  trailPoints: L.LatLng[];
  mode: Mode;
}

function arrowIcon(mode: Mode, yaw_rad: number): L.DivIcon {
  // The arrow points along +x at yaw 0; the screen's y grows downwards, so a positive yaw turns it anticlockwise.
  const degrees = (-yaw_rad * 180) / Math.PI;
  const svg = `<svg width="28" height="28" viewBox="-14 -14 28 28" style="transform: rotate(${degrees.toFixed(1)}deg)">
    <path d="M 12 0 L -8 -7 L -4 0 L -8 7 Z" fill="${modeColours[mode]}" stroke="#111" stroke-width="1.5"/></svg>`;
  return L.divIcon({ html: svg, className: `boat-marker mode-${mode}`, iconSize: [28, 28], iconAnchor: [14, 14] });
}

function ellipsePoints(x: number, y: number, major: number, minor: number, angle: number): L.LatLng[] {
  const points: L.LatLng[] = [];
  for (let i = 0; i < 36; ++i) {
    const t = (i / 36) * 2 * Math.PI;
    const a = kEllipseSigmas * major * Math.cos(t);
    const b = kEllipseSigmas * minor * Math.sin(t);
    points.push(L.latLng(y + a * Math.sin(angle) + b * Math.cos(angle), x + a * Math.cos(angle) - b * Math.sin(angle)));
  }
  return points;
}

export class MapView {
  private readonly map: L.Map;
  private readonly boats = new Map<string, BoatLayers>();
  private tilesShown = false;
  private fitted = false;

  constructor(element: HTMLElement, private readonly onBoatClick: (boat: string) => void) {
    this.map = L.map(element, { crs: L.CRS.Simple, minZoom: -5, maxZoom: 5, zoomSnap: 0.25, attributionControl: false });
    this.map.setView([0, 0], -1);
    L.control.scale({ imperial: false, maxWidth: 150 }).addTo(this.map);
  }

  showTiles(tiles: Tiles): void {
    if (this.tilesShown || tiles.tiles.length === 0 || tiles.tile_size_m <= 0) return;
    const size = tiles.tile_size_m;
    const bounds = L.latLngBounds([]);
    for (const tile of tiles.tiles) {
      const corners = L.latLngBounds([tile.iy * size, tile.ix * size], [(tile.iy + 1) * size, (tile.ix + 1) * size]);
      bounds.extend(corners);
      if (tile.top_view) L.imageOverlay(`tiles/${tile.ix}_${tile.iy}.png`, corners, { className: "tile-top-view" }).addTo(this.map);
      else L.rectangle(corners, { color: "#555", weight: 1, fill: false }).addTo(this.map);
    }
    this.tilesShown = true;
    this.map.invalidateSize();  // the layout may have changed the container since the map was made
    this.map.fitBounds(bounds);
    this.fitted = true;
  }

  /// Draws the boat where its newest pose puts it; `trail` replaces the trail (a snapshot), else the pose extends it.
  updateBoat(row: BoatRow): void {
    if (!row.pose) return;
    const pose = row.pose;
    const mode = row.mode ?? pose.mode;
    const here = L.latLng(pose.y_m, pose.x_m);
    let layers = this.boats.get(row.boat_id);
    if (!layers) {
      const marker = L.marker(here, { icon: arrowIcon(mode, pose.yaw_rad), title: row.boat_id, keyboard: false });
      marker.on("click", () => this.onBoatClick(row.boat_id));
      marker.bindTooltip(row.boat_id, { permanent: true, direction: "right", offset: [12, 0], className: "boat-label" });
      layers = {
        marker,
        trail: L.polyline([], { color: modeColours[mode], weight: 2, opacity: 0.7 }),
        ellipse: L.polygon([], { color: modeColours[mode], weight: 1, fillOpacity: 0.15 }),
        trailPoints: [],
        mode,
      };
      layers.trail.addTo(this.map);
      layers.ellipse.addTo(this.map);
      marker.addTo(this.map);
      this.boats.set(row.boat_id, layers);
    }
    if (row.trail) layers.trailPoints = row.trail.map(([x, y]) => L.latLng(y, x));
    const last = layers.trailPoints[layers.trailPoints.length - 1];
    if (!last || last.distanceTo(here) > 0.5) layers.trailPoints.push(here);
    if (layers.trailPoints.length > kTrailPoints) layers.trailPoints.splice(0, layers.trailPoints.length - kTrailPoints);
    layers.trail.setLatLngs(layers.trailPoints);
    layers.trail.setStyle({ color: modeColours[mode] });
    layers.ellipse.setLatLngs(ellipsePoints(pose.x_m, pose.y_m, pose.sigma_major_m, pose.sigma_minor_m, pose.ellipse_angle_rad));
    layers.ellipse.setStyle({ color: modeColours[mode] });
    layers.marker.setLatLng(here);
    if (layers.mode !== mode) {
      layers.marker.setIcon(arrowIcon(mode, pose.yaw_rad));
      layers.mode = mode;
    }
    const element = layers.marker.getElement();
    if (element) {
      const svg = element.querySelector("svg");
      if (svg) svg.style.transform = `rotate(${((-pose.yaw_rad * 180) / Math.PI).toFixed(1)}deg)`;
      element.dataset.boat = row.boat_id;
      element.dataset.xM = pose.x_m.toFixed(2);
      element.dataset.yM = pose.y_m.toFixed(2);
    }
  }

  /// Without tiles to frame the view, frames the boats (once).
  fitBoats(): void {
    if (this.fitted || this.boats.size === 0) return;
    const bounds = L.latLngBounds([...this.boats.values()].map((b) => b.marker.getLatLng()));
    this.map.fitBounds(bounds.pad(0.5), { maxZoom: 1 });
    this.fitted = true;
  }

  centreOn(boat: string): void {
    const layers = this.boats.get(boat);
    if (layers) this.map.panTo(layers.marker.getLatLng());
  }
}

export function legend(element: HTMLElement): void {
  element.innerHTML = (Object.keys(modeColours) as Mode[])
    .map((mode) => `<span><i style="background:${modeColours[mode]}"></i>${mode}</span>`)
    .join("");
  element.insertAdjacentHTML("beforeend", `<span>ellipse: ${kEllipseSigmas} σ</span>`);
}
