#!/usr/bin/env bash
# The Blender matrix: the test suite inside Debian roots that carry newer Blenders:
#   trixie  Debian 13, Blender 4.3, Python 3.13
#   sid     Debian unstable, Blender 5.2, Python 3.14
# Usage (as root), from anywhere:
#   bash tests/matrix.sh [SUITE ...]              the whole suite (tests/run_all.sh) in each root
#   bash tests/matrix.sh --prepare [SUITE ...]    only make the roots and install their packages
#   bash tests/matrix.sh --run CMD [SUITE ...]    CMD in each root, from the copied source
# SUITE defaults to "trixie sid". Each root is made once with debootstrap, from the mirror in the
# host's own apt sources, and kept in $LWR_ROOTS (default /var/cache/livewire-remesh/roots) for
# the next run. /dev and /proc are mounted inside a root only while a command runs there. The
# project is built inside each root from a fresh copy of the source (its build/ is kept, so a
# second run rebuilds only what changed), and each root's compiled module is copied back into
# addon/livewire_remesh/, where the host's addon_zip target packs the modules of every Python.
# The benchmarks are the host's alone (LWR_BENCH=OFF in the roots).
# The host's build/dist/livewire_remesh.zip, when there is one, is copied to /src/host.zip.
set -euo pipefail
cd "$(dirname "$0")/.."
roots="${LWR_ROOTS:-/var/cache/livewire-remesh/roots}"
mode=test
command="bash tests/run_all.sh"
case "${1:-}" in
  --prepare) mode=prepare; shift ;;
  --run) mode=run; command="$2"; shift 2 ;;
esac
suites=("$@")
[ ${#suites[@]} -gt 0 ] || suites=(trixie sid)

bash .ci/ensure_packages.sh debootstrap
# The mirror the host itself uses: no host name is written into the project.
mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
[ -n "$mirror" ] || mirror=$(awk '/^deb / {print $2; exit}' /etc/apt/sources.list)

mounted=()
unmount_all() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[i]}" 2>/dev/null || umount -l "${mounted[i]}"
  done
  mounted=()
}
trap unmount_all EXIT
trap 'unmount_all; exit 1' INT TERM

# Runs a command inside a root, /dev and /proc mounted for just that long.
in_root() {
  local root="$1"; shift
  mount --bind /dev "$root/dev"; mounted+=("$root/dev")
  mount -t proc proc "$root/proc"; mounted+=("$root/proc")
  local rc=0
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
    CI="${CI:-}" LWR_BENCH=OFF /bin/bash -c "$*" || rc=$?
  unmount_all
  return $rc
}

make_root() {
  local suite="$1" root="$roots/$1"
  [ -f "$root/.lwr-root-ready" ] && return 0
  echo "matrix: making the $suite root in $root (debootstrap from $mirror)"
  rm -rf "$root" "$root.partial"; mkdir -p "$roots"
  if ! debootstrap --variant=minbase "$suite" "$root.partial" "$mirror" \
      >"$roots/$suite.debootstrap.log" 2>&1; then
    tail -n 20 "$roots/$suite.debootstrap.log"; return 1
  fi
  # A frozen mirror's unstable Release file may be past its Valid-Until date.
  echo 'Acquire::Check-Valid-Until "false";' >"$root.partial/etc/apt/apt.conf.d/99lwr-valid-until"
  # Blender reads the mounted file systems from /etc/mtab, which minbase leaves out.
  ln -sf /proc/self/mounts "$root.partial/etc/mtab"
  mv "$root.partial" "$root"
  touch "$root/.lwr-root-ready"
}

# A fresh copy of the source (tracked and new files) and of the shared meshes.
copy_source() {
  local root="$1"
  mkdir -p "$root/src/main" "$root/src/shared"
  # Each work tree keeps its own build/ in the root: after another tree's copy, objects built
  # from that tree's sources look newer than this tree's (tar keeps mtimes) and are not rebuilt.
  local origin prev
  origin=$(printf %s "$PWD" | tr / _)
  prev=$(cat "$root/src/origin" 2>/dev/null || true)
  if [ "$prev" != "$origin" ]; then
    if [ -n "$prev" ] && [ -d "$root/src/main/build" ]; then
      rm -rf "$root/src/build$prev"; mv "$root/src/main/build" "$root/src/build$prev"
    fi
    rm -rf "$root/src/main/build"
    [ ! -d "$root/src/build$origin" ] || mv "$root/src/build$origin" "$root/src/main/build"
    echo "$origin" >"$root/src/origin"
  fi
  find "$root/src/main" -mindepth 1 -maxdepth 1 ! -name build -exec rm -rf {} +
  git ls-files -co --exclude-standard -z | tar --null --ignore-failed-read -T - -cf - 2>/dev/null \
    | tar -xf - -C "$root/src/main"
  rm -rf "$root/src/shared/data"; cp -a ../shared/data "$root/src/shared/data"
  rm -f "$root/src/host.zip"
  [ ! -f build/dist/livewire_remesh.zip ] || cp build/dist/livewire_remesh.zip "$root/src/host.zip"
}

status=0
for suite in "${suites[@]}"; do
  start=$SECONDS
  root="$roots/$suite"
  # One user of a root at a time: each run copies its own source into the root's /src.
  mkdir -p "$roots"; exec 9>"$roots/$suite.lock"; flock 9
  make_root "$suite"
  copy_source "$root"
  if [ $mode = prepare ]; then
    in_root "$root" "cd /src/main && bash .ci/setup.sh --packages-only"
    echo "matrix: $suite root ready in $((SECONDS - start)) s"
    continue
  fi
  echo "matrix: $suite: $command"
  if in_root "$root" "cd /src/main && $command"; then
    echo "matrix: $suite passed in $((SECONDS - start)) s"
  else
    echo "matrix: $suite FAILED after $((SECONDS - start)) s"; status=1
  fi
  [ $mode = run ] || cp "$root"/src/main/addon/livewire_remesh/_native.cpython-*.so addon/livewire_remesh/ 2>/dev/null || true
  flock -u 9
done
exit $status
