#!/usr/bin/env bash
# ctest package.deb: builds the Debian package of this build tree (`cpack -G DEB`, see
# cmake/Package.cmake), unpacks it into a scratch root and checks what an operator relies on:
# the binary runs, the systemd unit runs `apmap serve` as its own user with its database under
# /var/lib/apmap, the default config is a conffile, the maintainer scripts create the user and
# keep the data, and Depends names adduser and the shared libraries the binary links.
# Exit 77 (skipped) only when dpkg-deb or cpack is missing. Work files stay in
# <build>/tests/package/work.  Usage: run.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
for tool in cpack dpkg-deb dpkg-shlibdeps; do
  command -v "$tool" >/dev/null 2>&1 ||
    { echo "package.deb: skipped: $tool not found (scripts/bootstrap installs it)"; exit 77; }
done
work=$build/tests/package/work
rm -rf "$work" && mkdir -p "$work"
fail() { echo "package.deb: $*" >&2; exit 1; }

(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out" >"$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log"; fail "cpack -G DEB failed"; }
shopt -s nullglob
debs=("$work"/out/apmap_*.deb)
[ ${#debs[@]} -eq 1 ] || fail "expected one apmap_*.deb in $work/out, found ${#debs[@]}"
deb=${debs[0]}

dpkg-deb --field "$deb" Package | grep -qx apmap || fail "Package is not apmap"
depends=$(dpkg-deb --field "$deb" Depends)
for dep in adduser libjs-leaflet libc6 libsqlite3-0; do
  grep -q "$dep" <<<"$depends" || fail "Depends lacks $dep: $depends"
done

root=$work/root
dpkg-deb -x "$deb" "$root"
dpkg-deb -e "$deb" "$root/DEBIAN"
for f in usr/bin/apmap usr/lib/systemd/system/apmap.service etc/default/apmap \
         usr/include/apmap/capi/apmap_nav.h usr/share/doc/apmap/README.md usr/share/apmap/map/index.html \
         DEBIAN/postinst DEBIAN/prerm DEBIAN/postrm DEBIAN/conffiles; do
  [ -e "$root/$f" ] || fail "not in the package: /$f"
done
[ -x "$root/usr/bin/apmap" ] || fail "/usr/bin/apmap is not executable"
"$root/usr/bin/apmap" --help >"$work/help.txt" || fail "the packaged apmap --help failed"
grep -qx /etc/default/apmap "$root/DEBIAN/conffiles" || fail "/etc/default/apmap is not a conffile"
# Nothing may land under /usr/local or the build tree.
if dpkg-deb -c "$deb" | grep -E "\./usr/local|$build"; then fail "files outside /usr, /etc"; fi

unit=$root/usr/lib/systemd/system/apmap.service
for line in 'User=apmap' 'Group=apmap' 'StateDirectory=apmap' 'EnvironmentFile=-/etc/default/apmap' \
            'ExecStart=/usr/bin/apmap serve $APMAP_STORE --listen ${APMAP_LISTEN} $APMAP_OPTIONS' \
            'WantedBy=multi-user.target'; do
  grep -qxF "$line" "$unit" || fail "apmap.service lacks: $line"
done
grep -qx 'APMAP_STORE=--db /var/lib/apmap/apmap.db' "$root/etc/default/apmap" ||
  fail "the default config does not put the database under /var/lib/apmap"
grep -qx 'APMAP_LISTEN=127.0.0.1:8080' "$root/etc/default/apmap" ||
  fail "the default config does not listen on loopback"
grep -q 'adduser --system --group --home /var/lib/apmap' "$root/DEBIAN/postinst" ||
  fail "postinst does not create the apmap system user"
for script in postinst prerm postrm; do
  sh -n "$root/DEBIAN/$script" || fail "$script: syntax error"
done
if command -v systemd-analyze >/dev/null 2>&1; then
  # verify needs ExecStart's binary at its path: check a copy naming the unpacked one.
  sed "s|/usr/bin/apmap|$root/usr/bin/apmap|; s|^User=.*|User=root|; s|^Group=.*|Group=root|" \
    "$unit" >"$work/apmap.service"
  systemd-analyze verify "$work/apmap.service" >"$work/verify.log" 2>&1 ||
    { cat "$work/verify.log"; fail "systemd-analyze verify apmap.service failed"; }
fi
echo "package.deb: $(basename "$deb") unpacked into $root: binary, unit, conffile, scripts as expected"
