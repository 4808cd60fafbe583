#!/usr/bin/env bash
# The operator-command key's lifecycle (firmware/firmware.mk): made once outside the build tree
# (folder 0700, file 0600), kept by `make clean`, never overwritten by a build, replaced only by
# `make key-new`; the build tree's link and the generated C follow it; a build tree's own key file
# from before is moved into the key folder, not replaced. Runs make on a scratch BUILD and
# HC_KEY_DIR only (the gen-key target: no compile).
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
b=$tmp/build k=$tmp/keys
mk() { make --no-print-directory -s BUILD="$1" HC_KEY_DIR="$k" "${@:2}" >"$tmp/make.log" 2>&1; }
gen() { mk "$1" "$1/gen/keys/hc_secoc_key.c"; }
key=$k/hc_cmac.key
check "a first build makes the key" gen "$b"
expect_eq "the key is 16 bytes" 16 "$(wc -c <"$key" 2>/dev/null | tr -d ' ')"
expect_eq "the key file is mode 0600" 600 "$(stat -c %a "$key" 2>/dev/null)"
expect_eq "the key folder is mode 0700" 700 "$(stat -c %a "$k" 2>/dev/null)"
expect_eq "the build tree links to it" "$key" "$(readlink "$b/keys/hc_cmac.key")"
sum1=$(sha256sum <"$key") c1=$(sha256sum <"$b/gen/keys/hc_secoc_key.c")
check "make clean" mk "$b" clean
check "make clean removed the build tree" test ! -e "$b"
expect_eq "make clean kept the key" "$sum1" "$(sha256sum <"$key")"
check "a build after clean" gen "$b"
expect_eq "the build after clean uses the same key" "$c1" "$(sha256sum <"$b/gen/keys/hc_secoc_key.c")"
check "a second build tree" gen "$tmp/other"
expect_eq "a second build tree uses the same key" "$c1" "$(sha256sum <"$tmp/other/gen/keys/hc_secoc_key.c")"
check "make key-new" mk "$b" key-new
test "$sum1" != "$(sha256sum <"$key")" && pass "make key-new replaced the key" || fail "make key-new" "the key is unchanged"
expect_eq "the new key is mode 0600" 600 "$(stat -c %a "$key")"
check "a build after key-new" gen "$b"
test "$c1" != "$(sha256sum <"$b/gen/keys/hc_secoc_key.c")" && pass "the generated key follows key-new" ||
  fail "the generated key follows key-new" "unchanged"
# a build tree that still holds its own key file, and no key folder yet
rm -rf "$k" "$tmp/old"
mkdir -p "$tmp/old/keys"
head -c 16 /dev/urandom >"$tmp/old/keys/hc_cmac.key"
old=$(sha256sum <"$tmp/old/keys/hc_cmac.key")
check "a build of a tree with its own key file" gen "$tmp/old"
expect_eq "its key moved into the key folder" "$old" "$(sha256sum <"$key")"
expect_eq "and the tree links to it" "$key" "$(readlink "$tmp/old/keys/hc_cmac.key")"
finish
