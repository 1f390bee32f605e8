# Install rules and the Debian package (issue 20).
#
#   cmake --install build/release --prefix P    P/bin/silofill (+ silofill-mpi), P/share/silofill/{scenes,
#                                               sweeps,reference}, P/share/doc/silofill, P/share/man/man1
#   cpack --preset deb                          build/release/silofill_<version>-1_<arch>.deb
#
# The build tree mirrors the installed layout, so that the program finds its shipped data the same way in
# both (app/src/shipped_data.hpp): share/silofill beside the programs is a link to the source tree's data/.
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/share")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}/data" "${PROJECT_BINARY_DIR}/share/silofill" SYMBOLIC)

install(TARGETS silofill RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
if(SILOFILL_MPI)
  install(TARGETS silofill-mpi RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
install(DIRECTORY data/scenes data/sweeps data/reference DESTINATION "${CMAKE_INSTALL_DATADIR}/silofill")
install(FILES README.md DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(DIRECTORY docs/ DESTINATION "${CMAKE_INSTALL_DOCDIR}/docs" PATTERN prototypes EXCLUDE)

# The manual page, written by the built program from its own --help texts (the fuzz build runs nothing).
if(NOT SILOFILL_FUZZ)
  set(SILOFILL_MAN_PAGE "${PROJECT_BINARY_DIR}/share/man/man1/silofill.1.gz")
  add_custom_command(
    OUTPUT "${SILOFILL_MAN_PAGE}"
    COMMAND "${CMAKE_COMMAND}" -DPROGRAM=$<TARGET_FILE:silofill> -DOUTPUT=${SILOFILL_MAN_PAGE}
            -P "${PROJECT_SOURCE_DIR}/cmake/SilofillManPage.cmake"
    DEPENDS silofill "${PROJECT_SOURCE_DIR}/cmake/SilofillManPage.cmake"
    COMMENT "Writing the manual page silofill(1) from the commands' --help"
    VERBATIM)
  add_custom_target(silofill_man_page ALL DEPENDS "${SILOFILL_MAN_PAGE}")
  install(FILES "${SILOFILL_MAN_PAGE}" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
  if(SILOFILL_MPI)
    install(FILES "${SILOFILL_MAN_PAGE}" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1" RENAME silofill-mpi.1.gz)
  endif()
endif()

# The Debian package. Its Depends are what dpkg-shlibdeps finds the programs link against (SUNDIALS, GSL,
# Boost.Iostreams, toml++, fmt, the C++ runtime; OpenMPI with silofill-mpi), and gnuplot, which draws
# every figure.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME silofill)
set(CPACK_PACKAGE_VENDOR silofill)
set(CPACK_PACKAGE_CONTACT "silofill developers <silofill@users.noreply.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "theory-versus-simulation studies of granular silo filling")
# The long description; CPack puts the summary above it as the synopsis and indents its lines.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "silofill fills a 2-D silo with grains that differ only in friction, with a granular lattice gas, \
and compares the profiles it measures with the continuum theory of surface flows (BCRE, Boutreux-de \
Gennes), as in Karolyi, Kertesz, Havlin, Makse and Stanley, Europhys. Lett. (1998).")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")
if(SILOFILL_MPI)
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openmpi-bin")
endif()
set(CPACK_STRIP_FILES ON)
include(CPack)
