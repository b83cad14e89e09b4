# fourpopd with its catalogue on a named volume and the token as a secret, plus a one-shot
# client that submits a small collision and waits for its four-population record.
# From the repository root (docs/deploy.md):
#   head -c 32 /dev/urandom | base64 > deploy/fourpop_token && chmod 0644 deploy/fourpop_token
#   docker compose -f deploy/docker-compose.yml up -d fourpopd
#   docker compose -f deploy/docker-compose.yml run --rm submit-example
---
name: fourpop

services:
  fourpopd:
    image: fourpop:0.1.0
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    # fourpopd is PID 1 otherwise; an init forwards SIGTERM and reaps children.
    init: true
    restart: unless-stopped
    environment:
      # One worker running one collision at a time on two threads; raise both with the CPUs.
      FOURPOPD_WORKERS: "1"
      FOURPOPD_THREADS_PER_JOB: "2"
      FOURPOPD_LOG_LEVEL: info
    secrets:
      - fourpop_token
    volumes:
      - fourpop-data:/var/lib/fourpop
    ports:
      # Loopback of the host only; publish on all interfaces only behind TLS (docs/deploy.md).
      - "127.0.0.1:50051:50051"

  submit-example:
    image: fourpop:0.1.0
    profiles: ["example"]
    depends_on:
      fourpopd:
        condition: service_healthy
    entrypoint: ["fourpop"]
    # The collision of k8s/batch/small-collision.json, given as flags: about 2,200 particles,
    # 4.5 ms of contact after 0.5 ms of approach (the filling factors default to 0.35 and the
    # lattice spacing to 2.6 mm). Raise --end-time to follow it to its final state.
    command:
      - --server
      - fourpopd:50051
      - --token-file
      - /run/secrets/fourpop_token
      - submit
      - --target-radius
      - "0.02"
      - --projectile-radius
      - "0.01"
      - --velocity
      - "5"
      - --end-time
      - "0.005"
      - --wait
    secrets:
      - fourpop_token
    restart: "no"

volumes:
  fourpop-data:

secrets:
  fourpop_token:
    # Read by UID 10001 inside the containers: the file must be readable by it (docs/deploy.md).
    file: ./fourpop_token
