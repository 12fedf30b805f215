# pumatune: a coordinator and N stateless workers. Works with docker-compose 1.29 and `docker
# compose` v2 (no version:, no name:, no container_name, no start_interval).
#   cd deploy && cp .env.example .env     # then set PUMATUNE_TOKEN in .env
#   docker-compose up -d --scale worker=3
# The image is built from the repository (`docker-compose build`; on a machine with no registry,
# run deploy/build-base-image.sh first) or taken as PUMATUNE_IMAGE.
services:
  coordinator:
    image: ${PUMATUNE_IMAGE:-pumatune:local}
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    command: ["coordinator"]
    environment:
      PUMATUNE_TOKEN: ${PUMATUNE_TOKEN:?set PUMATUNE_TOKEN, e.g. in deploy/.env}
      PUMATUNE_DB: /var/lib/pumatune/pumatune.db
      PUMATUNE_LISTEN: 0.0.0.0:50051
      PUMATUNE_WORKER_LISTEN: 0.0.0.0:50052
      PUMATUNE_TASK_DEADLINE: ${PUMATUNE_TASK_DEADLINE:-30s}
      # Prometheus metrics at /metrics (deploy/README.md, "Metrics").
      PUMATUNE_METRICS_LISTEN: 0.0.0.0:9464
      # The read-only web dashboard, with the token (deploy/README.md, "The web dashboard").
      PUMATUNE_HTTP_LISTEN: 0.0.0.0:8080
      # The CLI inside the container (`docker-compose exec coordinator pumatune ...`).
      PUMATUNE_ADDR: 127.0.0.1:50051
    volumes:
      - pumatune-data:/var/lib/pumatune
    ports:
      # [HOST_IP:]HOST_PORT for clients and for workers on other machines.
      - "${PUMATUNE_CLIENT_PORT:-50051}:50051"
      - "${PUMATUNE_WORKER_PORT:-50052}:50052"
      - "${PUMATUNE_METRICS_PORT:-9464}:9464"
      - "${PUMATUNE_HTTP_PORT:-8080}:8080"
    healthcheck:
      test: ["CMD", "pumatune", "health", "--addr", "127.0.0.1:50051"]
      interval: 2s
      timeout: 5s
      retries: 30
      start_period: 5s
    stop_grace_period: 20s
    restart: unless-stopped

  worker:
    image: ${PUMATUNE_IMAGE:-pumatune:local}
    command: ["worker"]
    environment:
      PUMATUNE_COORDINATOR: coordinator:50052
      PUMATUNE_TOKEN: ${PUMATUNE_TOKEN:?set PUMATUNE_TOKEN, e.g. in deploy/.env}
      PUMATUNE_THREADS: ${PUMATUNE_WORKER_THREADS:-1}
      # SERVING while connected to the coordinator; the healthcheck asks it.
      PUMATUNE_HEALTH_LISTEN: 127.0.0.1:50053
      # Each worker's metrics, for a Prometheus on the compose network (worker:9464, one per
      # replica in Docker's DNS); not published on the host.
      PUMATUNE_METRICS_LISTEN: 0.0.0.0:9464
    depends_on:
      coordinator:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "pumatune", "health", "--addr", "127.0.0.1:50053"]
      interval: 5s
      timeout: 5s
      retries: 6
      start_period: 5s
    stop_grace_period: 20s
    restart: unless-stopped

volumes:
  pumatune-data:
