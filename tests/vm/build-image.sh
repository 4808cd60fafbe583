#!/usr/bin/env bash
# build-image.sh VMDIR: make sure VMDIR holds a stock Debian kernel and a busybox initramfs that
# can bring up vcan0, and print their paths as two lines "KERNEL=<path>" and "INITRD=<path>".
#
# Idempotent and cached; safe to run concurrently (flock on VMDIR/.build.lock):
#   VMDIR/kernel/<kver>/      the parts of linux-image-<kver> we need, extracted with dpkg-deb:
#                             boot/vmlinuz-<kver> and the module folders listed in MOD_DIRS.
#                             Skipped when present (no apt access then, works offline).
#                             Plus vmlinux, the uncompressed PVH-bootable ELF, when possible.
#   VMDIR/initramfs-<kver>.cpio.gz
#                             busybox-static + tests/vm/init + the modules listed in load order
#                             (resolved with `modinfo -F depends`, decompressed). Rebuilt when
#                             tests/vm/init or this script is newer than it.
# Which kernel: $VM_KERNEL_PKG (e.g. linux-image-6.1.0-58-amd64) if set; else the newest one
# already cached; else the package that `apt-cache depends linux-image-amd64` names, fetched with
# `apt-get download` (one package, never the glob of all kernels).
# WITH_VCAN_BUSYBOX overrides the static busybox put in the initramfs [/bin/busybox].
# Fails loudly (exit 1, message starting "with-vcan:") when a tool, the package, or a module is
# missing.
set -euo pipefail

die() { echo "with-vcan: $*" >&2; exit 1; }
say() { echo "with-vcan: $*" >&2; }

(($# == 1)) || die "usage: build-image.sh VMDIR"
vmdir=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
init_src=$here/init

# The modules the guest needs, as roots: their dependencies are resolved with modinfo.
ROOT_MODULES="virtio_pci 9pnet_virtio 9p can-raw can-bcm vcan"
# Where those modules and their dependencies live inside lib/modules/<kver>/kernel/.
MOD_DIRS="drivers/virtio drivers/net/can net/can net/9p fs/9p fs/netfs fs/fscache"

for tool in dpkg-deb modinfo cpio gzip find flock; do
  command -v "$tool" >/dev/null || die "'$tool' not found (Debian packages: dpkg, kmod, cpio, gzip, findutils, util-linux)"
done
[[ -f $init_src ]] || die "missing $init_src"

mkdir -p "$vmdir"
exec 9>"$vmdir/.build.lock"
flock 9

# --- 1. the kernel -------------------------------------------------------------------------
pick_cached() {  # newest <kver> with a vmlinuz under VMDIR/kernel/
  local k
  for k in "$vmdir"/kernel/*/vmlinuz; do
    [[ -f $k ]] && basename "$(dirname "$k")"
  done | sort -V | tail -n1
}

if [[ -n ${VM_KERNEL_PKG:-} ]]; then
  pkg=$VM_KERNEL_PKG
  kver=${pkg#linux-image-}
elif kver=$(pick_cached) && [[ -n $kver ]]; then
  pkg=linux-image-$kver
else
  command -v apt-cache >/dev/null || die "no cached kernel in $vmdir/kernel and no apt-cache to find one"
  kernel_dep() { apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}'; }
  pkg=$(kernel_dep)
  if [[ -z $pkg && $(id -u) -eq 0 ]]; then
    say "apt-cache knows no linux-image-amd64; running apt-get update once"
    apt-get update -q >&2 || true
    pkg=$(kernel_dep)
  fi
  [[ -n $pkg ]] || die "apt-cache depends linux-image-amd64 names no linux-image-<version> package (run 'apt-get update' first, or set VM_KERNEL_PKG)"
  kver=${pkg#linux-image-}
fi
kdir=$vmdir/kernel/$kver

if [[ ! -f $kdir/vmlinuz ]]; then
  command -v apt-get >/dev/null || die "kernel $pkg not cached in $kdir and apt-get is missing"
  tmp=$(mktemp -d "$vmdir/.kernel.XXXXXX")
  trap 'rm -rf "$tmp"' EXIT
  say "downloading $pkg (once; cached in $kdir)"
  sandbox=()
  [[ $(id -u) -eq 0 ]] && sandbox=(-o APT::Sandbox::User=root)
  (cd "$tmp" && apt-get download -q "${sandbox[@]}" "$pkg" >&2) ||
    die "apt-get download $pkg failed (run 'apt-get update' first, or set VM_KERNEL_PKG)"
  deb=$(ls "$tmp"/*.deb 2>/dev/null | head -n1)
  [[ -n $deb ]] || die "apt-get download $pkg produced no .deb"
  members=("./boot/vmlinuz-$kver" "./boot/config-$kver" "./lib/modules/$kver/modules.builtin")
  for d in $MOD_DIRS; do members+=("./lib/modules/$kver/kernel/$d"); done
  mkdir "$tmp/x"
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$tmp/x" "${members[@]}" ||
    die "extracting ${members[*]} from $deb failed"
  mkdir -p "$tmp/k"
  mv "$tmp/x/boot/vmlinuz-$kver" "$tmp/k/vmlinuz"
  mv "$tmp/x/boot/config-$kver" "$tmp/k/config"
  mv "$tmp/x/lib/modules/$kver" "$tmp/k/modules"
  echo "$(basename "$deb")" >"$tmp/k/package"
  mkdir -p "$vmdir/kernel"
  rm -rf "$kdir"
  mv "$tmp/k" "$kdir"
  rm -rf "$tmp"
  trap - EXIT
fi
[[ -f $kdir/vmlinuz && -d $kdir/modules/kernel ]] || die "kernel cache $kdir is incomplete: remove it and retry"

# The bzImage spends ~7 s of TCG time in the BIOS and decompressing itself. When the kernel has a
# PVH entry (CONFIG_PVH=y, ELF note 0x12), QEMU boots the uncompressed ELF vmlinux directly and
# the kernel starts in under 1 s. Extract it once from the xz payload; else boot the bzImage.
boot=$kdir/vmlinuz
if [[ ! -f $kdir/vmlinux && ! -f $kdir/vmlinux.none ]] && grep -q '^CONFIG_PVH=y' "$kdir/config" && grep -q '^CONFIG_KERNEL_XZ=y' "$kdir/config" &&
   command -v xz >/dev/null && command -v readelf >/dev/null; then
  off=$({ LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$kdir/vmlinuz" || true; } | head -n1 | cut -d: -f1)
  # (xz stops after the first stream; process substitution keeps tail's SIGPIPE out of pipefail)
  if [[ -n $off ]] && xz -dc --single-stream < <(tail -c +$((off + 1)) "$kdir/vmlinuz") >"$kdir/vmlinux.tmp" 2>/dev/null &&
     LC_ALL=C readelf -n "$kdir/vmlinux.tmp" 2>/dev/null | grep -q 'Xen.*(0x00000012)'; then
    mv "$kdir/vmlinux.tmp" "$kdir/vmlinux"
  else
    rm -f "$kdir/vmlinux.tmp"
    : >"$kdir/vmlinux.none"
    say "no PVH vmlinux could be extracted from $kdir/vmlinuz; booting the bzImage (about 7 s slower)"
  fi
fi
[[ -f $kdir/vmlinux ]] && boot=$kdir/vmlinux

# --- 2. cached? -----------------------------------------------------------------------------
initrd=$vmdir/initramfs-$kver.cpio.gz
if [[ -f $initrd && $initrd -nt $init_src && $initrd -nt ${BASH_SOURCE[0]} && $initrd -nt $kdir/vmlinuz ]]; then
  printf 'KERNEL=%s\nINITRD=%s\n' "$boot" "$initrd"
  exit 0
fi

# --- 3. module load order ----------------------------------------------------------------------
moddir=$kdir/modules
declare -A seen=()
order=()
modfile() {  # modfile NAME: path of NAME.ko[.xz|.zst|.gz] under moddir (- and _ are the same)
  local n=$1 a b f
  a=${n//_/-} b=${n//-/_}
  f=$(find "$moddir/kernel" \( -name "$n.ko*" -o -name "$a.ko*" -o -name "$b.ko*" \) -print -quit)
  [[ -n $f ]] && echo "$f"
}
builtin_mod() {
  local a=${1//_/-} b=${1//-/_}
  grep -qE "/($a|$b)\.ko\$" "$moddir/modules.builtin" 2>/dev/null
}
resolve() {  # depth-first: dependencies before the module
  local m=$1 f d
  [[ -n ${seen[$m]:-} ]] && return 0
  seen[$m]=1
  if builtin_mod "$m"; then return 0; fi
  f=$(modfile "$m") || die "module '$m' not found in $moddir/kernel/{${MOD_DIRS// /,}} (kernel $kver): is CONFIG for it =m?"
  for d in $(modinfo -F depends "$f" | tr ',' ' '); do resolve "$d"; done
  order+=("$m:$f")
}
for m in $ROOT_MODULES; do resolve "$m"; done

# --- 4. the initramfs ----------------------------------------------------------------------------
busybox=${WITH_VCAN_BUSYBOX:-/bin/busybox}
[[ -x $busybox ]] || die "$busybox not found: install busybox-static (apt-get install busybox-static)"
[[ $(head -c4 "$busybox" | tail -c3) == ELF ]] || die "$busybox is not an ELF binary"
if LC_ALL=C ldd "$busybox" 2>&1 | grep -q '=>'; then
  die "$busybox is dynamically linked; the initramfs needs busybox-static (apt-get install busybox-static)"
fi
say "building $initrd"
stage=$(mktemp -d "$vmdir/.initramfs.XXXXXX")
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage"/{bin,dev,proc,sys,mnt,lib/modules}
cp "$busybox" "$stage/bin/busybox"
for applet in $("$busybox" --list); do
  [[ $applet == busybox ]] || ln -s busybox "$stage/bin/$applet"
done
install -m 0755 "$init_src" "$stage/init"
: >"$stage/lib/modules/load-order"
for e in "${order[@]}"; do
  m=${e%%:*} f=${e#*:}
  out=$stage/lib/modules/$m.ko
  case $f in
    *.ko)     cp "$f" "$out" ;;
    *.ko.xz)  xz -dc "$f" >"$out" || die "xz -dc $f failed (install xz-utils)" ;;
    *.ko.zst) zstd -qdc "$f" >"$out" || die "zstd -dc $f failed (install zstd)" ;;
    *.ko.gz)  gzip -dc "$f" >"$out" || die "gzip -dc $f failed" ;;
    *) die "unknown module format: $f" ;;
  esac
  echo "$m" >>"$stage/lib/modules/load-order"
done
echo "$kver" >"$stage/lib/modules/kernel-version"
(cd "$stage" && find . -mindepth 1 | LC_ALL=C sort | cpio --quiet -o -H newc -R 0:0) | gzip -9n >"$initrd.tmp.$$"
mv "$initrd.tmp.$$" "$initrd"
say "modules, in load order: $(tr '\n' ' ' <"$stage/lib/modules/load-order")"
printf 'KERNEL=%s\nINITRD=%s\n' "$boot" "$initrd"
