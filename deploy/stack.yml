# pumatune on a Docker Swarm: one coordinator pinned to a labelled node, N workers spread over the
# nodes. For `docker stack deploy` (Engine 20.10, Compose file format 3.8), which ignores build:,
# depends_on and restart: (see deploy.* below) and reads no .env file: the variables come from the
# shell. deploy/README.md, "Running on a Docker Swarm".
#   docker node update --label-add pumatune.coordinator=true NODE   # where the history lives
#   openssl rand -hex 16 >~/.pumatune-token
#   PUMATUNE_TOKEN_SECRET_FILE=~/.pumatune-token \
#     docker stack deploy --resolve-image never -c deploy/stack.yml pumatune
# Both services use dnsrr (no virtual IP, no IPVS) and publish in host mode (no ingress routing
# mesh), so that the stack works where a swarm's VIP or mesh do not; the image resolves names
# with glibc (GRPC_DNS_RESOLVER=native in deploy/Dockerfile), as gRPC's c-ares does not resolve
# swarm service names.
version: "3.8"

services:
  coordinator:
    image: ${PUMATUNE_IMAGE:-pumatune:local}
    command: ["coordinator"]
    environment:
      # The token is the secret's file, not a variable (docker inspect would show it).
      PUMATUNE_TOKEN_FILE: /run/secrets/pumatune_token
      PUMATUNE_DB: /var/lib/pumatune/pumatune.db
      PUMATUNE_LISTEN: 0.0.0.0:50051
      PUMATUNE_WORKER_LISTEN: 0.0.0.0:50052
      PUMATUNE_TASK_DEADLINE: ${PUMATUNE_TASK_DEADLINE:-30s}
      # Prometheus metrics at /metrics (deploy/README.md, "Metrics").
      PUMATUNE_METRICS_LISTEN: 0.0.0.0:9464
      # The read-only web dashboard, with the token (deploy/README.md, "The web dashboard").
      PUMATUNE_HTTP_LISTEN: 0.0.0.0:8080
      # The CLI inside the container (`docker exec CONTAINER pumatune ...`).
      PUMATUNE_ADDR: 127.0.0.1:50051
    secrets:
      - source: pumatune_token
        target: pumatune_token  # /run/secrets/pumatune_token
        uid: "10001"  # the image's user pumatune
        gid: "10001"
        mode: 0400
    volumes:
      # A local volume (<stack>_pumatune-data) on the node the constraint below names: SQLite
      # stays on that one node, and the coordinator with it.
      - pumatune-data:/var/lib/pumatune
    ports:
      # Host mode: published on the coordinator's node only, bound on all its addresses; clients
      # and workers outside the swarm dial NODE:PORT.
      - target: 50051
        published: ${PUMATUNE_CLIENT_PORT:-50051}
        protocol: tcp
        mode: host
      - target: 50052
        published: ${PUMATUNE_WORKER_PORT:-50052}
        protocol: tcp
        mode: host
      - target: 9464
        published: ${PUMATUNE_METRICS_PORT:-9464}
        protocol: tcp
        mode: host
      - target: 8080
        published: ${PUMATUNE_HTTP_PORT:-8080}
        protocol: tcp
        mode: host
    healthcheck:
      # gRPC health needs no token.
      test: ["CMD", "pumatune", "health", "--addr", "127.0.0.1:50051"]
      interval: 2s
      timeout: 5s
      retries: 30
      start_period: 5s
    stop_grace_period: 20s
    deploy:
      mode: replicated
      replicas: 1  # one writer of the SQLite file
      endpoint_mode: dnsrr
      placement:
        constraints:
          - node.labels.pumatune.coordinator == true
      restart_policy:
        condition: any
        delay: 2s
      update_config:
        # The old task stops (and checkpoints) before the new one opens the file; the host-mode
        # ports could not be bound twice anyway.
        order: stop-first
        failure_action: rollback
      rollback_config:
        order: stop-first

  worker:
    image: ${PUMATUNE_IMAGE:-pumatune:local}
    command: ["worker"]
    environment:
      # The service name in the stack's DNS: dnsrr answers with the coordinator task's address.
      PUMATUNE_COORDINATOR: coordinator:50052
      PUMATUNE_TOKEN_FILE: /run/secrets/pumatune_token
      PUMATUNE_THREADS: ${PUMATUNE_WORKER_THREADS:-1}
      # SERVING while connected to the coordinator; the healthcheck asks it.
      PUMATUNE_HEALTH_LISTEN: 127.0.0.1:50053
      # Each worker's metrics, for a Prometheus on the stack's network (tasks.worker:9464, one
      # address per task); not published.
      PUMATUNE_METRICS_LISTEN: 0.0.0.0:9464
    secrets:
      - source: pumatune_token
        target: pumatune_token
        uid: "10001"
        gid: "10001"
        mode: 0400
    healthcheck:
      test: ["CMD", "pumatune", "health", "--addr", "127.0.0.1:50053"]
      interval: 5s
      timeout: 5s
      retries: 6
      start_period: 5s
    stop_grace_period: 20s
    deploy:
      mode: replicated
      replicas: ${PUMATUNE_WORKERS:-2}  # then `docker service scale <stack>_worker=N`
      endpoint_mode: dnsrr
      resources:
        limits:
          # One core per evaluation thread (PUMATUNE_WORKER_THREADS).
          cpus: "${PUMATUNE_WORKER_CPUS:-1}"
          memory: ${PUMATUNE_WORKER_MEMORY:-512M}
      restart_policy:
        condition: any
        delay: 2s
      placement:
        preferences:
          - spread: node.id
      update_config:
        # A new worker joins running jobs before an old one leaves (its tasks go to the others).
        parallelism: 1
        delay: 5s
        order: start-first
        failure_action: rollback

volumes:
  pumatune-data:

secrets:
  pumatune_token:
    # A file whose first line is the token; the stack makes the secret <stack>_pumatune_token of
    # it (docker stack rm removes it). A secret cannot change: a new token needs the stack removed
    # or the secret renamed.
    file: ${PUMATUNE_TOKEN_SECRET_FILE:?set PUMATUNE_TOKEN_SECRET_FILE to a file holding the token}

networks:
  default:
    driver: overlay
    # `docker run --network <stack>_default IMAGE jobs --addr coordinator:50051 ...` can join.
    attachable: true
