# `cmake --install build/release --prefix PREFIX` and `cpack -G DEB` (docs/install.md). The program needs
# nothing from the source tree at run time: the shaders' SPIR-V and the ColorChecker reference are compiled
# in (cmake/Shaders.cmake, pipeline/colour/deps.cmake). The reference data is installed as well, for
# `vitrine color calibrate --reference-file` and for readers who want the published values.
include(GNUInstallDirs)
install(TARGETS vitrine RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/colour/colorchecker_refs.csv ${PROJECT_SOURCE_DIR}/data/colour/ciede2000_sharma.csv
              ${PROJECT_SOURCE_DIR}/data/colour/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vitrine/colour)
# Debian's layout: /usr/share/doc/<package>/ (GNUInstallDirs would use the project's name, "Vitrine").
file(GLOB VITRINE_DOCS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${VITRINE_DOCS} DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/vitrine)

set(CPACK_PACKAGE_NAME vitrine)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "museum artefacts from scans and photographs to measured, light 3D models")
set(CPACK_PACKAGE_CONTACT "Vitrine project")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# The shared libraries the binary links (OpenCV, OpenImageIO, TBB, glfw, the Vulkan loader, ...) become
# Depends through dpkg-shlibdeps. What it runs or loads at run time without linking cannot be found that
# way: COLMAP (`vitrine reconstruct`, a subprocess) and a Vulkan driver (the loader opens it; Mesa's
# lavapipe runs on any CPU).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "colmap, mesa-vulkan-drivers")
include(CPack)
