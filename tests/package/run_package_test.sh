#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Debian package's whole cycle on this machine (tests/package/README.md):
#   run_package_test.sh BUILD_DIR
# builds the .deb from BUILD_DIR (a configured and built Release tree) with cpack, installs it
# with apt, checks its files, its conffile and its user, runs the installed kiosk headless as
# that user on the installed bundle, runs lintian (no error allowed), then removes and purges
# it and checks that nothing is left. Needs root (or sudo). A sketchmo package already
# installed is purged first; this test always purges what it installed.
set -euo pipefail
build=$(cd "${1:?usage: run_package_test.sh BUILD_DIR}" && pwd)
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
export DEBIAN_FRONTEND=noninteractive
start=$(date +%s)
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else fail "$what"; fi; }
step() { echo "== $* ($(($(date +%s) - start)) s)"; }

programs=(sketchmo-kiosk sketchmo-build sketchmo-inspect sketchmo-query sketchmo-export
          sketchmo-mocap-dump)
share=/usr/share/sketchmo
unit=/lib/systemd/system/sketchmo-kiosk.service
wants=/etc/systemd/system/multi-user.target.wants/sketchmo-kiosk.service

purge() { "${sudo[@]}" dpkg --purge sketchmo >/dev/null 2>&1 || true; }
if dpkg-query -W -f='${Status}' sketchmo 2>/dev/null | grep -q "ok installed"; then
  echo "run_package_test: sketchmo is installed; purging it first"
  purge
fi
trap purge EXIT

step "cpack"
out=$build/package
rm -rf "$out"
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$out" >"$build/cpack.log" 2>&1 ||
  { cat "$build/cpack.log"; exit 1; }
deb=$(ls "$out"/sketchmo_*.deb)
echo "package: $deb ($(du -h "$deb" | cut -f1))"
control=$(dpkg-deb --field "$deb")
echo "$control" | grep -E "^(Package|Version|Architecture|Depends|Installed-Size):"
check "Depends names libsystemd0 (the kiosk speaks sd_notify)" \
  grep -q "libsystemd0" <<<"$(echo "$control" | grep "^Depends:")"
check "kiosk.conf is a conffile" \
  grep -qx "/etc/sketchmo/kiosk.conf" <<<"$(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles)"

step "install"
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "$deb" >"$build/apt.log" 2>&1 ||
  { cat "$build/apt.log"; exit 1; }
check "installed" grep -q "install ok installed" <<<"$(dpkg-query -W -f='${Status}' sketchmo)"
for p in "${programs[@]}"; do
  check "/usr/bin/$p" test -x "/usr/bin/$p"
  check "man page of $p" test -s "/usr/share/man/man1/$p.1.gz"
done
check "the kiosk's man page lists --record-dir" grep -q -- "--record-dir" <<<"$(zcat /usr/share/man/man1/sketchmo-kiosk.1.gz)"
check "default bundle" test -s "$share/default.sketchmo"
check "corpus" test -s "$share/cmu/index.csv"
check "corpus motions" test "$(find "$share/cmu" -name '*.gz' | wc -l)" -eq 82
check "demo session" test -s "$share/demo/clean_to_playback.evemu"
check "config" test -s /etc/sketchmo/kiosk.conf
check "config names the installed bundle" grep -qx "bundle = $share/default.sketchmo" /etc/sketchmo/kiosk.conf
check "unit" test -s "$unit"
check "unit runs /usr/bin/sketchmo-kiosk" grep -q "^ExecStart=/usr/bin/sketchmo-kiosk " "$unit"
check "unit has the watchdog" grep -qx "WatchdogSec=60" "$unit"
for opt in Type=notify User=sketchmo ProtectSystem=strict ProtectHome=yes PrivateTmp=yes \
           NoNewPrivileges=yes DevicePolicy=closed "DeviceAllow=char-input rw" \
           "DeviceAllow=char-drm rw"; do
  check "unit: $opt" grep -qx "$opt" "$unit"
done
check "unit enabled for boot" test -L "$wants"
check "sysusers.d entry" test -s /usr/lib/sysusers.d/sketchmo.conf
check "copyright" test -s /usr/share/doc/sketchmo/copyright
check "operator guide" test -s /usr/share/doc/sketchmo/OPERATING.md
check "kiosk linked with libsystemd" grep -q libsystemd <<<"$(ldd /usr/bin/sketchmo-kiosk)"
if command -v systemd-analyze >/dev/null; then
  # Only our unit's own lines: a container lacks units it orders itself after.
  verify=$(systemd-analyze verify "$unit" 2>&1 | grep "sketchmo-kiosk.service:" || true)
  check "systemd-analyze verify: ${verify:-clean}" test -z "$verify"
fi

step "user"
check "user sketchmo" getent passwd sketchmo
groups=" $(id -nG sketchmo) "
for g in input video render; do check "sketchmo in $g" grep -q " $g " <<<"$groups"; done
check "sketchmo has no login shell" grep -q "nologin$" <<<"$(getent passwd sketchmo)"
check "sketchmo is a system user" test "$(id -u sketchmo)" -lt 1000

step "headless demo as sketchmo"
tmp=$(mktemp -d)
chmod 0777 "$tmp"
demo_log=$tmp/demo.log
rc=0
"${sudo[@]}" runuser -u sketchmo -- /usr/bin/sketchmo-kiosk --config /etc/sketchmo/kiosk.conf \
  --headless --replay "$share/demo/clean_to_playback.evemu" \
  --screenshot "$tmp/demo.png" --report "$tmp/demo.json" >"$demo_log" 2>&1 || rc=$?
cat "$demo_log"
check "demo exit status 0 (was $rc)" test "$rc" -eq 0
check "demo found 49_18 first" grep -q "sketch 1 (5 strokes): candidates 49_18" "$demo_log"
check "demo ends on playback" grep -q "final screen: playback" "$demo_log"
check "screenshot is a PNG" test "$(head -c 8 "$tmp/demo.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a
check "report says playback" grep -q '"final_screen": "playback"' "$tmp/demo.json"
inspect=$(/usr/bin/sketchmo-inspect "$share/default.sketchmo" 2>&1 || true)
check "installed bundle passes inspect" grep -q "content_hash: [0-9a-f]* (matches)" <<<"$inspect"
check "inspect --motions lists 82 motions" \
  test "$(/usr/bin/sketchmo-inspect --motions "$share/default.sketchmo" | grep -c "^[0-9]*_[0-9]* ")" -eq 82
rm -rf "$tmp"

step "reinstall keeps an edited conffile"
"${sudo[@]}" sed -i 's/^idle-timeout = 90$/idle-timeout = 123/' /etc/sketchmo/kiosk.conf
"${sudo[@]}" dpkg -i "$deb" >"$build/reinstall.log" 2>&1 || { cat "$build/reinstall.log"; exit 1; }
check "edited kiosk.conf kept" grep -qx "idle-timeout = 123" /etc/sketchmo/kiosk.conf
check "still enabled for boot" test -L "$wants"

step "lintian"
# As root lintian says so and goes on; --fail-on error: warnings are listed, not fatal.
lint=$(lintian --fail-on error --tag-display-limit 0 "$deb" 2>&1) && lint_rc=0 || lint_rc=$?
echo "$lint"
check "lintian: no error (status $lint_rc)" test "$lint_rc" -eq 0
check "lintian: no E: line" test "$(grep -c '^E:' <<<"$lint" || true)" -eq 0
echo "lintian warnings: $(grep -c '^W:' <<<"$lint" || true)"

step "remove"
"${sudo[@]}" dpkg -r sketchmo >/dev/null
for p in "${programs[@]}"; do
  check "removed /usr/bin/$p" test ! -e "/usr/bin/$p"
  check "removed the man page of $p" test ! -e "/usr/share/man/man1/$p.1.gz"
done
check "removed $share" test ! -e "$share"
check "removed the unit" test ! -e "$unit"
check "kept the conffile until purge" test -e /etc/sketchmo/kiosk.conf

step "purge"
"${sudo[@]}" dpkg --purge sketchmo >/dev/null
check "purged /etc/sketchmo" test ! -e /etc/sketchmo
check "purged the boot link" test ! -e "$wants"
check "purged /var/lib/sketchmo" test ! -e /var/lib/sketchmo
check "no deb-systemd-helper state left" \
  test -z "$(ls /var/lib/systemd/deb-systemd-helper-enabled /var/lib/systemd/deb-systemd-helper-masked 2>/dev/null | grep sketchmo || true)"
check "not known to dpkg" test -z "$(dpkg-query -W -f='${Status}' sketchmo 2>/dev/null | grep installed || true)"
trap - EXIT

step "done"
if [ "$failures" -ne 0 ]; then
  echo "package test: $failures check(s) failed"
  exit 1
fi
echo "package test: install, headless demo, lintian, remove and purge as expected"
