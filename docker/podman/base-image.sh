#!/usr/bin/env bash
# Puts debian:bookworm-slim into podman's image store, built from the Debian
# mirror with debootstrap, for machines that reach no image registry (this
# project's CI). Does nothing when the image is already there, so the
# Dockerfile builds unchanged, without pulling, wherever it runs.
# Usage: docker/podman/base-image.sh   (as root; CONTAINERS_CONF as for the tests)
set -euo pipefail
image=docker.io/library/debian:bookworm-slim
mirror=http://deb.debian.org/debian

if podman image exists "$image"; then exit 0; fi
root="$(mktemp -d /tmp/barsim-bookworm.XXXXXX)"
trap 'rm -rf "$root"' EXIT
echo "base-image: debootstrap bookworm into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.log" 2>&1 || { cat "$root.log" >&2; exit 1; }
rm -f "$root.log"
# The sources of the official image: bookworm, its updates and security.
rm -f "$root/etc/apt/sources.list"
cat > "$root/etc/apt/sources.list.d/debian.sources" << SOURCES
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
tar -C "$root" -c . | podman import --change 'CMD ["bash"]' - "$image" > /dev/null
echo "base-image: imported $image"
