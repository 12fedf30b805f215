#!/usr/bin/env bash
# Makes the base image that deploy/Dockerfile starts FROM, for machines that reach Debian's package
# mirror but no container registry: debootstraps a minimal bookworm and `docker import`s it under
# the very tag the Dockerfile names, so the same Dockerfile serves here and where
# `docker pull debian:bookworm-slim` works. Does nothing when the tag is already there (pulled or
# made earlier); --force makes it again.
#   bash deploy/build-base-image.sh [--force] [--tag TAG] [--mirror URL]
# Needs root (or sudo) for debootstrap; installs debootstrap with apt when it is missing.
set -euo pipefail

tag=${PUMATUNE_BASE_IMAGE:-debian:bookworm-slim}
mirror=${PUMATUNE_DEBIAN_MIRROR:-http://deb.debian.org/debian}
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --tag) tag=$2; shift ;;
    --mirror) mirror=$2; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "build-base-image: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

if [ "$force" -eq 0 ] && docker image inspect "$tag" >/dev/null 2>&1; then
  echo "base image: $tag is there"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "base image: installing debootstrap" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    debootstrap >/dev/null
fi

rootfs=$(mktemp -d "${TMPDIR:-/tmp}/pumatune-rootfs.XXXXXX")
cleanup() { $sudo rm -rf "$rootfs"; }
trap cleanup EXIT

echo "base image: debootstrap --variant=minbase bookworm from $mirror (a few minutes)" >&2
start=$(date +%s)
if ! $sudo debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$rootfs.log" 2>&1; then
  tail -n 30 "$rootfs.log" >&2
  rm -f "$rootfs.log"
  exit 1
fi
rm -f "$rootfs.log"

# As in Debian's own images: the updates and security suites, no recommends, no docs or man pages,
# no apt lists or caches left in the image.
security=${mirror%/debian}/debian-security
[ "$security" != "$mirror" ] || security=http://deb.debian.org/debian-security
$sudo tee "$rootfs/etc/apt/sources.list" >/dev/null <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
$sudo tee "$rootfs/etc/apt/apt.conf.d/docker-no-recommends" >/dev/null <<'EOF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
EOF
$sudo tee "$rootfs/etc/dpkg/dpkg.cfg.d/docker-slim" >/dev/null <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
EOF
$sudo rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/archives/*.deb \
  "$rootfs"/usr/share/doc/*/changelog* "$rootfs"/usr/share/man/* "$rootfs"/usr/share/info/*

$sudo tar --numeric-owner -C "$rootfs" -c . |
  docker import \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["bash"]' \
    --message "pumatune: debootstrap --variant=minbase bookworm $mirror" \
    - "$tag" >/dev/null
echo "base image: $tag made in $(( $(date +%s) - start )) s"
