#!/bin/bash
# shellcheck disable=SC2317  # (cleanup functions are reached through traps)
# The Debian package under a real systemd: builds the .deb from BUILD_DIR
# (cpack), makes a fresh minimal Debian root (debootstrap --variant=minbase,
# the same release and mirror as this machine's apt, plus systemd and the
# package's Depends), boots it in a user-mode-linux kernel with systemd as
# PID 1 (root file system: an ext4 image on ubd0, under a per-run
# copy-on-write file), and runs guest_check.sh in it: dpkg -i, enable --now,
# status, stictionctl, reload of a good and of a broken file, SIGHUP, the
# watchdog after SIGSTOP, stop. The guest writes its results to the run
# directory (hostfs); this script prints and asserts them.
#
# Cached in STICTION_DEPLOY_CACHE (default BUILD_DIR/cache/deploy):
#   root-KEY.tar      the debootstrapped root; KEY hashes the release, the
#                     architecture and the package list (systemd, dbus, kmod and
#                     the .deb's Depends), so a new dependency makes a new root
#   debs/             debootstrap's downloads (--cache-dir), for the next root
#   root-KEY-IKEY.img the ext4 image made from it (UML modules, fstab, the
#                     check unit); IKEY hashes this script and the UML version
# Reruns boot the cached image at once. Delete the directory to start afresh.
#
# Usage: deploy_test.sh BUILD_DIR [--keep]
# Exit: 0 every check passed; 1 a check failed or the guest did not report;
#       77 skipped, with the reason: not root, debootstrap or user-mode-linux
#       missing, the archive unreachable, or a UML kernel that cannot start here.
# Environment: STICTION_DEPLOY_CACHE, STICTION_DEPLOY_MIRROR (default: this
# machine's apt mirror), STICTION_DEPLOY_TIMEOUT (guest run, default 1200 s: it took 405 s at load 18),
# STICTION_DEPLOY_MEM (default 512M).
set -euo pipefail
export LC_ALL=C

PROG=deploy_test
build=$(cd "${1:?usage: deploy_test.sh BUILD_DIR [--keep]}" && pwd)
keep=0
[[ ${2:-} == --keep ]] && keep=1
here=$(cd "$(dirname "$0")" && pwd)
cache=${STICTION_DEPLOY_CACHE:-$build/cache/deploy}
guest_timeout=${STICTION_DEPLOY_TIMEOUT:-1200}
mem=${STICTION_DEPLOY_MEM:-512M}
uml=/usr/bin/linux
t_start=$SECONDS

say() { echo "$PROG: $*"; }
die() { echo "$PROG: FAIL: $*" >&2; exit 1; }
skip() { echo "$PROG: SKIP: $*"; exit 77; }
phase() { say "$1 ($((SECONDS - t_phase)) s)"; t_phase=$SECONDS; }
t_phase=$SECONDS

# --- what it needs -------------------------------------------------------------
[[ $(id -u) == 0 ]] || skip "needs root (debootstrap, chroot, ext4 image ownership)"
for tool in debootstrap mkfs.ext4 dpkg-deb cpack wget sha256sum tar "$uml"; do
  command -v "$tool" >/dev/null ||
    skip "$tool not found (apt-get install debootstrap e2fsprogs dpkg wget user-mode-linux cmake)"
done
uml_version=$("$uml" --version 2>/dev/null | awk '{ print $NF; exit }')
modules=/usr/lib/uml/modules/$uml_version
[[ -f $modules/modules.dep ]] || skip "no UML modules at $modules (apt-get install user-mode-linux)"
[[ -f $build/CPackConfig.cmake ]] || die "$build is not a configured build tree (no CPackConfig.cmake)"
# shellcheck disable=SC1091
suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
[[ -n $suite ]] || die "no VERSION_CODENAME in /etc/os-release"
arch=$(dpkg --print-architecture)

# This machine's mirror: the first archive serving $suite main, as apt itself
# read it from the .list and deb822 .sources files (its lists: apt-get update).
find_mirror() {
  apt-get indextargets --format '$(REPO_URI) $(RELEASE) $(COMPONENT)' 'Created-By: Packages' |
    awk -v suite="$suite" '!found && $2 == suite && $3 == "main" { sub(/\/$/, "", $1); print $1; found = 1 }'
}
mirror=${STICTION_DEPLOY_MIRROR:-$(find_mirror | head -1)}
[[ -n $mirror ]] || die "apt lists no mirror for $suite main (apt-get update?); set STICTION_DEPLOY_MIRROR"

# --- the package ---------------------------------------------------------------
work=$build/deploy-test
mkdir -p "$work" "$cache"
run=$(mktemp -d "$work/run.XXXXXX")
child=""
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ -n $child ]]; then
    kill -TERM "$child" 2>/dev/null || true
    for _ in $(seq 30); do kill -0 "$child" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$child" 2>/dev/null || true
    wait "$child" 2>/dev/null || true
  fi
  rm -f "$run/root.cow"  # sparse, but large: never kept
  if [[ $rc == 0 && $keep == 0 ]]; then
    rm -rf "$run"
  else
    say "run directory kept: $run"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

(cd "$build" && cpack -G DEB -B "$run/cpack" --config CPackConfig.cmake) >"$run/cpack.log" 2>&1 ||
  { tail -30 "$run/cpack.log"; die "cpack failed ($run/cpack.log)"; }
deb=$(ls "$run"/cpack/stictiond_*.deb 2>/dev/null | head -1)
[[ -n $deb ]] || die "cpack made no stictiond_*.deb ($run/cpack.log)"
cp "$deb" "$run/stictiond.deb"
rm -rf "$run/cpack/_CPack_Packages"
# Its Depends, without versions; the first of alternatives.
depends=$(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed -E 's/\|.*//; s/\(.*\)//; s/[[:space:]]//g' | grep -v '^$' | sort -u | tr '\n' ' ')
phase "package $(basename "$deb"), Depends: $depends"

# --- the root (cached) ---------------------------------------------------------
# kmod: systemd's kmod-static-nodes and modprobe@ units run /bin/kmod.
packages=$(echo systemd systemd-sysv dbus kmod $depends | tr ' ' '\n' | grep -v '^$' | sort -u | paste -sd, -)
key=$(printf 'root v1 %s %s minbase %s\n' "$suite" "$arch" "$packages" | sha256sum | cut -c1-16)
tarball=$cache/root-$key.tar
exec 9>"$cache/lock"
flock 9  # one debootstrap or image build at a time; concurrent runs then share them
if [[ ! -f $tarball ]]; then
  if ! wget -q --tries=2 --timeout=20 -O /dev/null "$mirror/dists/$suite/Release"; then
    skip "debootstrap cannot reach the Debian archive ($mirror/dists/$suite/Release)"
  fi
  say "debootstrap --variant=minbase $suite from $mirror (packages: $packages); cached as $tarball"
  stage=$(mktemp -d "$cache/debootstrap.XXXXXX")
  # --cache-dir: the .debs are kept, so a new package list downloads only what is new.
  mkdir -p "$cache/debs"
  if ! debootstrap --variant=minbase --include="$packages" --cache-dir="$cache/debs" \
    "$suite" "$stage/root" "$mirror" \
    >"$stage/debootstrap.log" 2>&1; then
    tail -20 "$stage/debootstrap.log"
    if grep -qE 'Failed getting release file|Couldn.t download|Failure trying to run: .*wget' "$stage/debootstrap.log"; then
      rm -rf "$stage"
      skip "debootstrap cannot download from $mirror"
    fi
    rm -rf "$stage"
    die "debootstrap failed"
  fi
  rm -rf "$stage/root/var/cache/apt/archives/"*.deb "$stage/root/var/lib/apt/lists/"*_Packages
  tar --numeric-owner --xattrs -C "$stage/root" -cf "$stage/root.tar" .
  mv -f "$stage/root.tar" "$tarball"
  rm -rf "$stage"
  phase "root made and cached ($(du -h "$tarball" | cut -f1))"
else
  say "root: cached $tarball"
fi

# --- the bootable image (cached): the root plus what booting it under UML needs
ikey=$(cat "$0" <(echo "$uml_version") | sha256sum | cut -c1-12)
image=$cache/root-$key-$ikey.img
if [[ ! -f $image ]]; then
  stage=$(mktemp -d "$cache/image.XXXXXX")
  root=$stage/root
  mkdir "$root"
  tar --numeric-owner --xattrs -C "$root" -xf "$tarball"
  # The UML kernel's modules (systemd loads autofs4, ipv6 ... with libkmod).
  mkdir -p "$root/lib/modules"
  cp -a "$modules" "$root/lib/modules/$uml_version"
  printf '/dev/ubda / ext4 rw,errors=remount-ro 0 0\n' >"$root/etc/fstab"
  echo stiction-uml >"$root/etc/hostname"
  printf '127.0.0.1 localhost\n127.0.1.1 stiction-uml\n' >"$root/etc/hosts"
  : >"$root/etc/machine-id"  # systemd makes one at boot
  # Nothing but the checks: no login prompts, no timers.
  for u in getty@.service serial-getty@.service console-getty.service autovt@.service \
    apt-daily.timer apt-daily-upgrade.timer e2scrub_all.timer fstrim.timer dpkg-db-backup.timer \
    systemd-timesyncd.service systemd-networkd-wait-online.service; do
    ln -sfn /dev/null "$root/etc/systemd/system/$u"
  done
  # The check unit: mounts the run directory named on the kernel command line
  # (stiction.run=DIR) over hostfs, runs its guest_check.sh, powers off.
  cat >"$root/usr/local/sbin/stiction-deploy-check" <<'SH'
#!/bin/bash
run=$(tr ' ' '\n' </proc/cmdline | sed -n 's/^stiction\.run=//p')
mkdir -p /mnt/run
if mount -t hostfs none /mnt/run -o "$run"; then
  bash /mnt/run/guest_check.sh /mnt/run >/mnt/run/guest.log 2>&1
  echo "guest_check.sh exit $?" >>/mnt/run/guest.log
else
  echo "deploy-check: cannot mount $run (hostfs)" >/dev/console
fi
sync
systemctl poweroff --no-block
SH
  chmod 0755 "$root/usr/local/sbin/stiction-deploy-check"
  cat >"$root/etc/systemd/system/stiction-deploy-check.service" <<'UNIT'
[Unit]
Description=stictiond deployment checks (then power off)
After=multi-user.target
[Service]
Type=oneshot
ExecStart=/usr/local/sbin/stiction-deploy-check
StandardOutput=journal+console
TimeoutStartSec=900
[Install]
WantedBy=multi-user.target
UNIT
  mkdir -p "$root/etc/systemd/system/multi-user.target.wants"
  ln -sfn /etc/systemd/system/stiction-deploy-check.service \
    "$root/etc/systemd/system/multi-user.target.wants/stiction-deploy-check.service"
  mkfs.ext4 -q -F -L stiction-root -d "$root" "$stage/root.img" 2G >"$stage/mkfs.log" 2>&1 ||
    { cat "$stage/mkfs.log"; rm -rf "$stage"; die "mkfs.ext4 -d failed"; }
  mv -f "$stage/root.img" "$image"
  rm -rf "$stage"
  # Images of older versions of this script are not needed any more.
  for old in "$cache"/root-"$key"-*.img; do [[ $old == "$image" ]] || rm -f "$old"; done
  phase "image made and cached: $image"
else
  say "image: cached $image"
fi
flock -u 9

# --- boot it -------------------------------------------------------------------
cp "$here/guest_check.sh" "$run/guest_check.sh"
uml_tmp=/dev/shm
findmnt -no OPTIONS -T /dev/shm 2>/dev/null | tr , '\n' | grep -qx noexec && uml_tmp=$run
uml_args=(
  "mem=$mem" "umid=stiction-deploy-$$" "uml_dir=$run/uml"
  "ubd0=$run/root.cow,$image" root=/dev/ubda rw init=/lib/systemd/systemd
  con=null ssl=null 'con0=null,fd:1' printk.time=1
  'initcall_blacklist=raid6_select_algo,strp_dev_init' zswap.enabled=0
  "stiction.run=$run" systemd.show_status=1
)
say "booting UML $uml_version with systemd as PID 1 (timeout $guest_timeout s; console: $run/console.log)"
env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="$run" TMPDIR="$uml_tmp" \
  setsid "$uml" "${uml_args[@]}" </dev/null >"$run/console.log" 2>&1 &
child=$!
deadline=$((SECONDS + guest_timeout))
shown=0
while kill -0 "$child" 2>/dev/null; do
  if ((SECONDS >= deadline)); then
    tail -20 "$run/console.log" || true
    die "the guest did not power off within $guest_timeout s"
  fi
  # Progress: the checks as they pass.
  if [[ -f $run/results.txt ]]; then
    n=$(wc -l <"$run/results.txt")
    if ((n > shown)); then sed -n "$((shown + 1)),${n}p" "$run/results.txt" | sed 's/^/  /'; shown=$n; fi
  fi
  sleep 0.5
done
wait "$child" || true
child=""
phase "guest ran and powered off"
if [[ -f $run/results.txt ]]; then
  n=$(wc -l <"$run/results.txt")
  ((n > shown)) && sed -n "$((shown + 1)),${n}p" "$run/results.txt" | sed 's/^/  /'
fi

# --- assert --------------------------------------------------------------------
# A kernel that never printed its banner could not run here (no ptrace, a
# seccomp filter, no executable tmpfs): the environment, not the package.
if ! grep -q 'Linux version' "$run/console.log"; then
  tail -5 "$run/console.log"
  skip "user-mode Linux cannot start here (console: $(tail -1 "$run/console.log" 2>/dev/null))"
fi
[[ -s $run/results.txt ]] || {
  tail -40 "$run/console.log"
  die "the guest reported nothing (console: $run/console.log)"
}
expected=(install no-procps enable-now active status-text stictionctl-status reload-good
  reload-good-ctl reload-bad reload-bad-ctl reload-bad-running sighup watchdog
  watchdog-serving stop stop-clean)
fail=0
for name in "${expected[@]}"; do
  grep -q "^PASS $name: " "$run/results.txt" || { echo "$PROG: check $name did not pass"; fail=1; }
done
grep -q '^FAIL ' "$run/results.txt" && fail=1
grep -q '^DONE ' "$run/results.txt" || { echo "$PROG: the checks did not finish"; fail=1; }
if ((fail)); then
  echo "--- guest.log"; tail -30 "$run/guest.log" 2>/dev/null || true
  echo "--- the unit's journal"; grep -E 'stictiond|stictionctl' "$run/journal.txt" 2>/dev/null | tail -40 || true
  die "deployment checks failed (run directory $run)"
fi
say "all ${#expected[@]} checks passed in $((SECONDS - t_start)) s"
