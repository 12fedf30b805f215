#!/bin/sh
# The image's entrypoint: the first argument picks the program, the rest go to it.
#   coordinator [FLAGS]   pumatune-coordinator (the default)
#   worker [FLAGS]        pumatune-worker
#   pumatune ARGS | cli ARGS
#                         the CLI, e.g. `docker run IMAGE cli health --addr HOST:50051`
#   any other command in PATH (sqlite3, sh, ...) runs as it is; anything else goes to the CLI:
#   `docker run IMAGE jobs --addr HOST:50051`.
set -e
case "${1:-coordinator}" in
  coordinator) [ $# -gt 0 ] && shift; exec pumatune-coordinator "$@" ;;
  worker) shift; exec pumatune-worker "$@" ;;
  pumatune|cli) shift; exec pumatune "$@" ;;
  -*) exec pumatune "$@" ;;
esac
# A program, not a shell builtin (`jobs` is both a builtin and a CLI subcommand).
case "$(command -v "$1" 2>/dev/null)" in
  /*) exec "$@" ;;
esac
exec pumatune "$@"
