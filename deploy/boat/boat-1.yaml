# One boat's configuration (docs/live-boat.md explains every field). Installed as /etc/rivermap/boat-1.yaml,
# run by rivermap-client@boat-1.service. Unknown fields are refused with the file and the field named.
boat_id: boat-1
# The map frame: copy it from the shore map's map.json ("projection"), so that the boat's poses and the
# server's corrections are in one frame.
map_frame:
  kind: local_enu
  origin:
    latitude_deg: 35.684
    longitude_deg: 139.774
    height_ellipsoidal_m: 38
  geoid_separation_m: 36.7
  zone: 0
water_level_m: 0            # map z of the water surface (the body frame sits on it)
lidars:
  # The horizontal VLP-32C: odometry. Its web page sets the destination ports (data, telemetry/position).
  - name: vlp32c
    model: VLP-32C
    role: odometry
    bind_address: 0.0.0.0
    data_port: 2368
    position_port: 8308
    calibration: /etc/rivermap/vlp32c.yaml   # the sensor's ROS velodyne calibration; omit for the nominal table
    mounting:                                # T_body_sensor: x forward, z up, metres
      translation_m: [0, 0, 1.8]
      rotation_xyzw: [0, 0, 0, 1]
  # The diagonal VLP-16 (45 degrees down over the bank): mapping; each Velodyne on ports of its own.
  - name: vlp16
    model: VLP-16
    role: other
    bind_address: 0.0.0.0
    data_port: 2369
    position_port: 8309
    mounting:
      translation_m: [0.6, 0, 1.6]
      rotation_xyzw: [0, 0.3826834, 0, 0.9238795]
gnss:
  source: gpsd              # gpsd (host, port), serial (device, baud) or none
  gpsd_host: 127.0.0.1
  gpsd_port: 2947
  epoch_quiet_s: 0.05       # an epoch's sentences are complete after this long without a new one
  antenna:                  # T_body_antenna (the position's lever arm)
    translation_m: [-0.8, 0.3, 2.4]
    rotation_xyzw: [0, 0, 0, 1]
shore:
  dds_profile: /etc/rivermap/dds.xml   # deploy/dds/field.xml with the shore server's address
  dds_domain: 0
  upload_every: 100         # every 100th sweep (10 s at 10 Hz) goes to the server for relocalization
  tile_cache: /var/lib/rivermap/tiles
  tile_radius_m: 150
recording:
  folder: /var/lib/rivermap/recording  # one pcap per LiDAR and the NMEA stream, rotating; omit: no recording
  budget_gb: 20             # the oldest files go when the folder would exceed this
  rotate_s: 300
  trajectory_log: /var/lib/rivermap/trajectory.tum
outputs:
  nmea_udp: 192.168.1.20:10110   # the autopilot / chart plotter: GGA, RMC, HDT of the fused pose
  nmea_talker: GN
