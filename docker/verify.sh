#!/usr/bin/env bash
# Proves the Docker recipe without a Docker engine: builds both stages of
# docker/Dockerfile, unchanged, with Debian's podman, runs the main job in the
# runtime image (the default target) and the test command in the build image. Slow (a full build and test run inside the image,
# without ccache); not part of CI. From the repository root, as root:
#
#   bash docker/verify.sh              # everything, with wall times
#   bash docker/verify.sh --base-only  # only make the base image
#
# No image registry is needed: the base image debian:bookworm is made locally
# with debootstrap from the Debian archive and imported under the name the
# Dockerfile's FROM asks for. `podman build --isolation chroot` and
# `buildah run --isolation chroot` work where a plain `podman run` cannot
# (machines that refuse setrlimit).
#
# With Docker instead: docker build -f docker/Dockerfile --target build -t dtmpc:build . &&
#   docker build -f docker/Dockerfile -t dtmpc . && docker run --rm dtmpc dtmpc run &&
#   docker run --rm dtmpc:build bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

base_only=0
[[ ${1:-} == --base-only ]] && base_only=1
image=localhost/dtmpc:verify-build
runtime_image=localhost/dtmpc:verify
base=docker.io/library/debian:bookworm
work=${DTMPC_VERIFY_DIR:-/var/tmp/dtmpc-verify}

tools=()
for t in podman buildah debootstrap; do command -v "$t" >/dev/null || tools+=("$t"); done
if ((${#tools[@]})); then
  echo "verify: installing ${tools[*]} (the verification's tools, not dtmpc's dependencies)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    podman buildah debootstrap uidmap fuse-overlayfs containers-storage
fi

seconds() { date +%s; }
report() { printf 'verify: %-34s %s (%d s)\n' "$1" "$2" "$3"; }

t0=$(seconds)
if podman image exists "$base"; then
  report "base image $base" "present" 0
else
  rm -rf "$work/rootfs"
  mkdir -p "$work"
  debootstrap --variant=minbase bookworm "$work/rootfs" http://deb.debian.org/debian
  tar -C "$work/rootfs" -c . | podman import - "$base"
  rm -rf "$work/rootfs"
  report "base image $base" "made with debootstrap" $(($(seconds) - t0))
fi
((base_only)) && exit 0

# The host's local CAs (/usr/local/share/ca-certificates), bind-mounted read-only
# for the RUN steps: machines whose HTTPS egress is intercepted trust an extra CA
# that a fresh debian:bookworm lacks, and `npm ci` (target dtmpc_web) then fails
# with SELF_SIGNED_CERT_IN_CHAIN. The image's ca-certificates package adds them
# to its bundle when install-deps.sh installs it (update-ca-certificates reads
# that directory), so the image trusts what the host trusts; where the
# directory is empty, as on a stock machine, nothing changes. (Mounting the
# host's bundle over /etc/ssl/certs/ca-certificates.crt instead breaks the
# package's configure step, which rewrites that file.)
local_ca=/usr/local/share/ca-certificates
mounts=()
[[ -d $local_ca ]] && mounts=(--volume "$local_ca:$local_ca:ro")

t1=$(seconds)
podman build --isolation chroot "${mounts[@]}" -f docker/Dockerfile --target build -t "$image" .
report "podman build --target build" "ok" $(($(seconds) - t1))
t1=$(seconds)
# The default target; its build stage is the one just built (the layer cache).
podman build --isolation chroot "${mounts[@]}" -f docker/Dockerfile -t "$runtime_image" .
report "podman build (runtime, default)" "ok" $(($(seconds) - t1))
for i in "$image" "$runtime_image"; do
  size=$(podman image inspect --format '{{.Size}}' "$i")
  report "image $i" "$((size / 1000000)) MB" 0
done

runtime=$(buildah from "$runtime_image")
container=$(buildah from "$image")
trap 'buildah rm "$runtime" "$container" >/dev/null' EXIT
t2=$(seconds)
# The main job, headless, in the runtime image: the closed-loop run of the default scenario.
# (The image's default command serves the dashboard instead and runs until stopped.)
buildah run --isolation chroot "${mounts[@]}" "$runtime" -- dtmpc run
report "main job (dtmpc run, runtime)" "ok" $(($(seconds) - t2))

t3=$(seconds)
buildah run --isolation chroot "${mounts[@]}" "$container" -- bash scripts/test.sh
report "test command (scripts/test.sh)" "ok" $(($(seconds) - t3))
report "total" "ok" $(($(seconds) - t0))
