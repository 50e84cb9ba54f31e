# roadside-tracker with Docker Compose (issue 6, item 4).
#
#   docker compose -f docker/compose.yaml up -d        # from the repository root
#   docker compose -f docker/compose.yaml logs -f
#
# Host networking: DDS discovery (SPDP multicast on 239.255.0.1:7400+) and the
# sensor's UDP stream (e.g. Ouster lidar port 7502) reach the process directly,
# with no port mapping and no NAT in between.
services:
  roadside-tracker:
    image: roadside-tracker:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: runtime
    network_mode: host
    restart: unless-stopped
    # The daemon exits 0 within a few seconds of SIGTERM.
    stop_grace_period: 10s
    # The same stance as the systemd unit: no capabilities, no new privileges,
    # a read-only root file system; state and logs are the only writable places.
    read_only: true
    cap_drop: [ALL]
    security_opt:
      - no-new-privileges:true
    tmpfs:
      - /tmp
    volumes:
      # The site's configuration (roadside-tracker.yaml, site boxes, DDS
      # security files, cyclonedds.xml), read-only.
      - /etc/roadside-tracker:/etc/roadside-tracker:ro
      - roadside-state:/var/lib/roadside-tracker
      - roadside-logs:/var/log/roadside-tracker
    environment:
      # Cyclone DDS settings (interfaces, unicast peers); see the README.
      CYCLONEDDS_URI: ${CYCLONEDDS_URI:-}
    # Into the host's journal when its Docker daemon supports it; remove to use
    # Docker's default json-file driver.
    logging:
      driver: journald
      options:
        tag: roadside-tracker

volumes:
  roadside-state:
  roadside-logs:
