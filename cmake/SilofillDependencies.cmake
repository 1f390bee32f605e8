# Every dependency comes from Debian 12 (scripts/install-deps installs them all).
# A missing one stops the configuration with the name of the Debian package to install.

macro(silofill_require name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "silofill needs ${name}, which was not found.\n"
      "Install the Debian package: apt-get install ${debian_package}\n"
      "(or run scripts/install-deps, which installs every dependency).")
  endif()
endmacro()

macro(silofill_require_header var header debian_package)
  find_path(${var} NAMES ${header})
  if(NOT ${var})
    message(FATAL_ERROR
      "silofill needs the header ${header}, which was not found.\n"
      "Install the Debian package: apt-get install ${debian_package}\n"
      "(or run scripts/install-deps, which installs every dependency).")
  endif()
endmacro()

silofill_require(SUNDIALS libsundials-dev 6.4 CONFIG)
silofill_require(GSL libgsl-dev 2.7)
silofill_require(Eigen3 libeigen3-dev 3.4 CONFIG)
silofill_require(Boost "libboost-dev libboost-iostreams-dev libboost-filesystem-dev" 1.74 COMPONENTS iostreams filesystem)
silofill_require(tomlplusplus libtomlplusplus-dev 3 CONFIG)
silofill_require(CLI11 libcli11-dev 2 CONFIG)
silofill_require(fmt libfmt-dev CONFIG)
silofill_require(nlohmann_json nlohmann-json3-dev 3 CONFIG)
silofill_require_header(GNUPLOT_IOSTREAM_INCLUDE_DIR gnuplot-iostream.h libgnuplot-iostream-dev)
silofill_require_header(RANDOM123_INCLUDE_DIR Random123/philox.h librandom123-dev)

find_program(GNUPLOT_EXECUTABLE gnuplot)
if(NOT GNUPLOT_EXECUTABLE)
  message(FATAL_ERROR "silofill needs gnuplot for its plots.\nInstall the Debian package: apt-get install gnuplot-nox")
endif()

if(SILOFILL_BUILD_TESTS OR SILOFILL_MPI)
  silofill_require(GTest "libgtest-dev libgmock-dev" CONFIG)
endif()
if(SILOFILL_MPI)
  silofill_require(MPI "libopenmpi-dev openmpi-bin" COMPONENTS CXX)
endif()
if(SILOFILL_BUILD_BENCH)
  silofill_require(benchmark libbenchmark-dev CONFIG)
endif()

# libquadmath ships with GCC; the R_t solver uses __float128 only within a thin band around the turning point.
find_library(QUADMATH_LIBRARY NAMES quadmath libquadmath.so.0 libquadmath.so
             HINTS /usr/lib/gcc/x86_64-linux-gnu/12 /usr/lib/x86_64-linux-gnu)
if(NOT QUADMATH_LIBRARY)
  message(FATAL_ERROR "silofill needs libquadmath (part of GCC). Install the Debian package: apt-get install build-essential")
endif()
# GCC finds quadmath.h by itself; clang (the fuzz preset) gets GCC's copy alone in a directory of its own
# (GCC's whole include directory would replace clang's intrinsics headers).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_file(QUADMATH_HEADER quadmath.h HINTS /usr/lib/gcc/x86_64-linux-gnu/12/include)
  if(NOT QUADMATH_HEADER)
    message(FATAL_ERROR "silofill needs quadmath.h (part of GCC 12). Install the Debian package: apt-get install gcc-12")
  endif()
  set(QUADMATH_INCLUDE_DIR "${CMAKE_BINARY_DIR}/quadmath-include")
  file(COPY "${QUADMATH_HEADER}" DESTINATION "${QUADMATH_INCLUDE_DIR}")
endif()
