# Sourced by .ci/quickstart-in-root and .ci/package: a Debian root made with debootstrap (minbase), reused
# once complete, and its mounts. Run as root.
#   root_make RELEASE DIR MIRROR  debootstrap into DIR unless DIR holds the completion marker (an
#                                 incomplete DIR, an interrupted debootstrap, is made again)
#   root_mount DIR                proc, sys, dev (with pts and shm) into DIR, and the host's
#                                 resolv.conf; each mount is added to ROOT_MOUNTS
#   root_unmount                  unmounts ROOT_MOUNTS, the last first (for an EXIT trap)
#   root_copy_sources SRC DIR     the git-tracked files of the tree SRC, as they are in its working
#                                 tree, into DIR/src/materialdeform (only changed files; build/ kept)
#   root_run DIR COMMAND          bash -c "cd /src/materialdeform && COMMAND" in DIR, with a clean
#                                 environment; each output line prefixed with the seconds since start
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

root_copy_sources() {
  # The git-tracked files of the working tree (uncommitted edits included), without build/.
  # Only files whose content differs are copied (and get a new time), so the kept build/ is
  # rebuilt incrementally even from a fresh clone, whose files are all new to make.
  local src=$1 dir=$2 dest=$2/src/materialdeform f
  mkdir -p "$dest"
  git -C "$src" ls-files -z --cached | sort -z >"$dir/.tracked"
  while IFS= read -r -d '' f; do
    [[ -e "$src/$f" ]] || continue # deleted in the working tree, not yet committed
    if ! cmp -s "$src/$f" "$dest/$f"; then
      mkdir -p "$dest/$(dirname "$f")"
      cp --preserve=mode "$src/$f" "$dest/$f"
    fi
  done <"$dir/.tracked"
  # Files no longer tracked go (build/ stays).
  (cd "$dest" && find . -path ./build -prune -o -type f -printf '%P\0' | sort -z) |
    comm -z -23 - "$dir/.tracked" | (cd "$dest" && xargs -0 -r rm -f)
  [[ -f "$dest/CMakeLists.txt" && -x "$dest/.ci/quickstart" ]]
}

root_run() {
  local dir=$1
  chroot "$dir" /usr/bin/env -i HOME=/root TERM="${TERM:-dumb}" CI=true LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
    bash -c "cd /src/materialdeform && $2" </dev/null 2>&1 |
    { local t0=$SECONDS line; while IFS= read -r line; do printf '[%4ds] %s\n' $((SECONDS - t0)) "$line"; done; }
}
