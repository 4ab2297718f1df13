# Install rules and the Debian package (`make package` -> build/aca_<version>_<arch>.deb).
# Layout (README, "Deploying on the box"):
#   /usr/bin/aca                           the controller
#   /etc/aca/aca.toml                      the box's config (a conffile: upgrades keep edits)
#   /lib/systemd/system/aca.service        the service (Type=notify, watchdog, Restart=no)
#   /lib/systemd/network/80-aca-can0.network   can0 for systemd-networkd
#   /usr/share/aca/{config,scenarios,tools}    example configs, scenarios, plot scripts
#   /usr/share/doc/aca                     README and docs/
# Telemetry rotates in the process (aca run --telemetry-max-mb, --telemetry-keep), so no
# logrotate rule is needed; journald keeps the console output.
include(GNUInstallDirs)

pkg_get_variable(ACA_SYSTEMD_UNIT_DIR systemd systemdsystemunitdir)
if(NOT ACA_SYSTEMD_UNIT_DIR)
  set(ACA_SYSTEMD_UNIT_DIR /lib/systemd/system)
endif()
get_filename_component(ACA_SYSTEMD_DIR ${ACA_SYSTEMD_UNIT_DIR} DIRECTORY)
# The service's config is /etc/aca/aca.toml whatever the prefix (the unit names it).
set(ACA_CONFIG_DIR /etc/aca)

install(TARGETS aca RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/box.toml DESTINATION ${ACA_CONFIG_DIR} RENAME aca.toml)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/aca.service DESTINATION ${ACA_SYSTEMD_UNIT_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/packaging/80-aca-can0.network
        DESTINATION ${ACA_SYSTEMD_DIR}/network)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aca/config)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aca/scenarios)
foreach(script ${ACA_TOOL_SCRIPTS})
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/${script} DESTINATION ${CMAKE_INSTALL_DATADIR}/aca/tools)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# dpkg keeps an edited /etc/aca/aca.toml across upgrades only if it is listed as a conffile.
file(WRITE ${PROJECT_BINARY_DIR}/packaging/conffiles "${ACA_CONFIG_DIR}/aca.toml\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME aca)
set(CPACK_PACKAGE_VENDOR "ACA")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "collision-avoidance controller for the GOOGOL GRB3016 arm")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # aca_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ACA firmware team <firmware@aca.invalid>")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends from the binary's libraries (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, can-utils")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/packaging/conffiles)
include(CPack)
