# SPDX-License-Identifier: MIT
# install() rules and the Debian package (CPack DEB), laid out in packaging/deb/README.md:
#   cpack --config build/release/CPackConfig.cmake -G DEB -B build/release/package
# The files name /usr paths (the unit's ExecStart, kiosk.conf's bundle), so the package is
# always rooted at /usr, whatever CMAKE_INSTALL_PREFIX a plain `cmake --install` uses.
include(GNUInstallDirs)

set(_pkg ${SKETCHMO_SOURCE_DIR}/packaging/deb)
set(_share ${CMAKE_INSTALL_DATADIR}/sketchmo)

# The default bundle, built from the shipped corpus whenever the corpus or the builder changes
# (tools/kiosk runs the kiosk on it; the package installs it).
if(SKETCHMO_DEFAULT_BUNDLE)
  file(GLOB_RECURSE _corpus CONFIGURE_DEPENDS ${SKETCHMO_SOURCE_DIR}/assets/cmu/*)
  set(SKETCHMO_DEFAULT_BUNDLE_FILE ${CMAKE_BINARY_DIR}/default.sketchmo)
  add_custom_command(OUTPUT ${SKETCHMO_DEFAULT_BUNDLE_FILE}
                     COMMAND sketchmo-build ${SKETCHMO_SOURCE_DIR}/assets/cmu
                             --out ${SKETCHMO_DEFAULT_BUNDLE_FILE} --threads 2 -q
                     DEPENDS sketchmo-build ${_corpus}
                     COMMENT "Building the default bundle from assets/cmu" VERBATIM)
  add_custom_target(sketchmo_default_bundle ALL DEPENDS ${SKETCHMO_DEFAULT_BUNDLE_FILE})
  install(FILES ${SKETCHMO_DEFAULT_BUNDLE_FILE} DESTINATION ${_share})
endif()

# The programs an operator or an animator runs; the evaluation and the session generator stay
# developer tools in the build tree.
set(_programs sketchmo-kiosk sketchmo-build sketchmo-inspect sketchmo-query sketchmo-export
              sketchmo-mocap-dump)
install(TARGETS ${_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Their manual pages, made from their --help at build time (packaging/deb/help_to_man.sh).
foreach(_program IN LISTS _programs)
  set(_man ${CMAKE_BINARY_DIR}/packaging/man/${_program}.1.gz)
  add_custom_command(OUTPUT ${_man}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/packaging/man
                     COMMAND sh ${_pkg}/help_to_man.sh $<TARGET_FILE:${_program}>
                             ${PROJECT_VERSION} ${_man}
                     DEPENDS ${_program} ${_pkg}/help_to_man.sh VERBATIM)
  list(APPEND _man_pages ${_man})
endforeach()
add_custom_target(sketchmo_man_pages ALL DEPENDS ${_man_pages})
install(FILES ${_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
# The corpus the bundle is built from (to rebuild it, or export clips on their own skeleton),
# and the demo session the headless kiosk replays.
install(DIRECTORY ${SKETCHMO_SOURCE_DIR}/assets/cmu DESTINATION ${_share}
        PATTERN make_corpus.sh EXCLUDE)
install(FILES ${SKETCHMO_SOURCE_DIR}/tests/data/sessions/clean_to_playback.evemu
        DESTINATION ${_share}/demo)
install(FILES ${SKETCHMO_SOURCE_DIR}/assets/kiosk/kiosk.conf DESTINATION /etc/sketchmo)
# The message catalogues (firmware_app/messages/MESSAGES.md), where options.h looks for them.
install(DIRECTORY ${SKETCHMO_SOURCE_DIR}/assets/kiosk/messages DESTINATION ${_share})
install(FILES ${SKETCHMO_SOURCE_DIR}/assets/systemd/sketchmo-kiosk.service
        DESTINATION /lib/systemd/system)
install(FILES ${SKETCHMO_SOURCE_DIR}/assets/systemd/sketchmo.sysusers
        DESTINATION lib/sysusers.d RENAME sketchmo.conf)
# Debian wants the changelog gzip-compressed with no time stamp (-n), at best compression.
set(_changelog_gz ${CMAKE_BINARY_DIR}/packaging/changelog.gz)
add_custom_command(OUTPUT ${_changelog_gz}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/packaging
                   COMMAND sh -c "gzip -9n < \"$0\" > \"$1\"" ${_pkg}/changelog ${_changelog_gz}
                   DEPENDS ${_pkg}/changelog VERBATIM)
add_custom_target(sketchmo_package_changelog ALL DEPENDS ${_changelog_gz})
install(FILES ${_pkg}/copyright ${_changelog_gz} ${SKETCHMO_SOURCE_DIR}/docs/OPERATING.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sketchmo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "sketchmo maintainers <maintainers@users.noreply.sketchmo.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "museum kiosk finding human motions from stick-figure sketches")
# CPack puts the summary first and indents the rest as Debian wants it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "A visitor sketches a stick-figure posture, or several in order, on a pen
tablet; sketchmo finds the motion-capture clips that contain those postures
and plays them back. The package holds the kiosk (a sandboxed systemd service
with a watchdog, running as the sketchmo system user), the offline tools that
build, inspect, query and export motion bundles, and a curated corpus of CMU
motion capture with its prebuilt default bundle.")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The kiosk's font; useradd where systemd-sysusers is absent (deb-systemd-helper comes with
# init-system-helpers, which is essential).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, passwd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${_pkg}/postinst ${_pkg}/prerm ${_pkg}/postrm
                                       ${_pkg}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
if(NOT LIBSYSTEMD_FOUND)
  message(WARNING "libsystemd not found: the packaged unit (Type=notify) needs a kiosk built "
                  "with it (apt-get install libsystemd-dev)")
endif()
include(CPack)
