# Sourced by .ci/quickstart-in-root and .ci/package: a Debian root made with debootstrap (minbase), reused
# once complete, and its mounts. Run as root.
#   root_make RELEASE DIR MIRROR  debootstrap into DIR unless DIR holds the completion marker (an
#                                 incomplete DIR, an interrupted debootstrap, is made again)
#   root_mount DIR                proc, sys, dev (with pts and shm) into DIR, and the host's
#                                 resolv.conf; each mount is added to ROOT_MOUNTS
#   root_unmount                  unmounts ROOT_MOUNTS, the last first (for an EXIT trap)
ROOT_MOUNTS=()

root_make() {
  local release=$1 dir=$2 mirror=$3 m
  if [[ -f "$dir/.materialdeform-complete" ]]; then
    echo "reusing the complete root $dir"
    return
  fi
  if ! command -v debootstrap >/dev/null; then
    apt-get update
    apt-get install -y --no-install-recommends debootstrap </dev/null
  fi
  if [[ -e "$dir" ]]; then
    for m in proc sys dev/pts dev; do
      if mountpoint -q "$dir/$m"; then umount -l "$dir/$m"; fi
    done
    rm -rf --one-file-system "$dir"
  fi
  debootstrap --variant=minbase "$release" "$dir" "$mirror"
  touch "$dir/.materialdeform-complete"
}

root_mount() {
  local dir=$1 m
  for m in proc sys dev; do
    mountpoint -q "$dir/$m" && continue
    if [[ "$m" == proc ]]; then
      mount -t proc proc "$dir/proc"
    else
      mount --rbind "/$m" "$dir/$m" && mount --make-rslave "$dir/$m"
    fi
    ROOT_MOUNTS+=("$dir/$m")
  done
  cp -L /etc/resolv.conf "$dir/etc/resolv.conf"
}

root_unmount() {
  local i
  for ((i = ${#ROOT_MOUNTS[@]} - 1; i >= 0; i--)); do
    umount -l "${ROOT_MOUNTS[i]}" 2>/dev/null || true
  done
}
