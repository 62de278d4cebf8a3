// The console's JSON (docs/console.md): what /api/* and the WebSocket's "live" messages hold.
export type Mode = "fix" | "float" | "odometry" | "gnss-only" | "initializing" | "lost";

export interface Pose {
  x_m: number;
  y_m: number;
  z_m: number;
  yaw_rad: number;
  sigma_major_m: number;
  sigma_minor_m: number;
  ellipse_angle_rad: number;
  mode: Mode;
  stamp_utc_s: number;
  age_s: number;
  latency_ms: number | null;
}

export interface LastCorrection {
  age_s: number | null;
  latency_ms: number | null;
  shift_m: number | null;
}

export interface ServerView {
  requests: number;
  corrections_ok: number;
  corrections_not_ok: number;
  rejected: number;
  last_status: string;
  last_processing_ms: number | null;
}

export interface BoatRow {
  boat_id: string;
  age_s: number;
  pose: Pose | null;
  mode?: Mode;
  gnss_quality?: number;
  uploads_sent?: number;
  corrections_applied?: number;
  corrections_refused?: number;
  last_correction?: LastCorrection;
  map_version?: number;
  tiles_held?: number;
  sensor_faults?: number;
  speed_mps: number | null;
  server?: ServerView;
  last_answer?: string;
  trail?: [number, number, Mode][];
}

export interface BoatDetail extends BoatRow {
  history: { utc_s: number; sigma_xy_m: number | null; correction_shift_m: number | null; correction_latency_ms: number | null; corrections_refused: number }[];
  corrections: {
    utc_s: number;
    scan_stamp_utc_s: number;
    request_id: number;
    status: string;
    reason: string;
    x_m: number | null;
    y_m: number | null;
    fitness_m: number | null;
    inlier_ratio: number | null;
    processing_ms: number | null;
    map_version: number;
  }[];
}

export interface ServerStatus {
  seen: boolean;
  status_age_s: number;
  server_id?: string;
  uptime_s?: number;
  map_version?: number;
  tiles_total?: number;
  tiles_loaded?: number;
  tile_memory_bytes?: number;
  workers?: number;
  queue_depth?: number;
  requests_answered?: number;
  requests_rejected?: number;
  requests_busy?: number;
  samples_wrong_partition?: number;
  uploads_throttled?: number;
  latency_p50_ms?: number | null;
  latency_p99_ms?: number | null;
  boats_seen?: number;
  rates?: { utc_s: number; answered_per_s: number; rejected_per_s: number; busy_per_s: number };
  history?: { utc_s: number; answered_per_s: number; rejected_per_s: number; busy_per_s: number; latency_p50_ms: number | null; latency_p99_ms: number | null; queue_depth: number }[];
}

export interface Alert {
  kind: string;
  boat: string;
  message: string;
  raised_utc_s: number;
  cleared_utc_s?: number | null;
}

export interface Tile {
  ix: number;
  iy: number;
  version: number;
  points: number;
  pcd_bytes: number;
  bt_bytes: number;
  pcd_sha256: string;
  top_view: boolean;
}

export interface Tiles {
  map_id: string;
  map_version: number;
  tile_size_m: number;
  from_server: boolean;
  tiles: Tile[];
  provenance?: { map_version: number; built_utc: string; band_z_m: [number, number]; passes: { scenario: string; pass: string; start_utc: string; trajectory: string; water_level_m: number; water_level_source: string; sweeps_used: number; gnss_fixed: number }[] };
}

export interface MapChange {
  state: "pending" | "persistent" | "applied";
  kind: "added" | "removed";
  voxels: number;
  voxel_m: number;
  min_m: [number, number, number];
  max_m: [number, number, number];
  boats: string[];
  boat_count: number;
  days: string[];
  day_count: number;
  first_seen_utc: string;
  last_seen_utc: string;
  votes_changed: number;
  votes_same: number;
  map_version?: number;
  applied_utc?: string;
  points_added?: number;
  points_removed?: number;
}

export interface MapChanges {
  from_server: boolean;
  age_s: number;
  server_id: string;
  map_version: number;
  scans: { offered: number; used: number; ignored: number; dropped: number; last_ignored_reason: string };
  pending: number;
  persistent: number;
  applied: number;
  changes: MapChange[];
}

export interface LiveMessage {
  type: "live";
  utc_s: number;
  boats: BoatRow[];
  server: ServerStatus;
  alerts: Alert[];
}
