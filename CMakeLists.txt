cmake_minimum_required(VERSION 3.18)
project(rotbeam VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(ROTBEAM_WERROR "Treat warnings as errors" OFF)
option(ROTBEAM_BUILD_TESTS "Build the test suite" ON)
option(ROTBEAM_BUILD_BENCH "Build the benchmark programs" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# NLopt: the derivative-free optimisers behind rb_tune (rotbeam tune, rotbeam paper).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# libmatio: MATLAB .mat output of the CLI's tables and matrices (cli/table_out.c).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# SUNDIALS 6.4 ships no pkg-config file: its CMake package gives the SUNDIALS:: targets.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS ida nvecserial)

set(ROTBEAM_WARN -Wall -Wextra -Wpedantic)
if(ROTBEAM_WERROR)
  list(APPEND ROTBEAM_WARN -Werror)
endif()

# ---- the library -------------------------------------------------------------------------
file(GLOB ROTBEAM_LIB_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/*.c
     ${PROJECT_SOURCE_DIR}/src/model/*.c
     ${PROJECT_SOURCE_DIR}/src/fe/*.c
     ${PROJECT_SOURCE_DIR}/src/linalg/*.c
     ${PROJECT_SOURCE_DIR}/src/modal/*.c
     ${PROJECT_SOURCE_DIR}/src/dynamics/*.c
     ${PROJECT_SOURCE_DIR}/src/control/*.c
     ${PROJECT_SOURCE_DIR}/src/study/*.c)
# The sources are compiled once (position-independent, hidden visibility: only what
# include/rotbeam.h declares is exported, by the visibility pragma in that header) into the
# static librotbeam.a (the CLI, tests and benchmarks link it) and the shared librotbeam.so.0
# (the Python package loads it; tests/check_exports.py compares its symbols with the header).
add_library(rotbeam_objects OBJECT ${ROTBEAM_LIB_SOURCES})
target_include_directories(rotbeam_objects
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(rotbeam_objects PRIVATE _DEFAULT_SOURCE)
target_compile_options(rotbeam_objects PRIVATE ${ROTBEAM_WARN})
set_target_properties(rotbeam_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                      C_VISIBILITY_PRESET hidden)
set(ROTBEAM_LIB_DEPS SUNDIALS::ida SUNDIALS::nvecserial
    PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::INIH PkgConfig::NLOPT m)
target_link_libraries(rotbeam_objects PRIVATE ${ROTBEAM_LIB_DEPS})
add_library(rotbeam STATIC $<TARGET_OBJECTS:rotbeam_objects>)
target_include_directories(rotbeam
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rotbeam PRIVATE ${ROTBEAM_LIB_DEPS})
set_target_properties(rotbeam PROPERTIES PUBLIC_HEADER ${PROJECT_SOURCE_DIR}/include/rotbeam.h)
add_library(rotbeam_shared SHARED $<TARGET_OBJECTS:rotbeam_objects>)
target_include_directories(rotbeam_shared
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rotbeam_shared PRIVATE ${ROTBEAM_LIB_DEPS})
target_link_options(rotbeam_shared PRIVATE -Wl,--no-undefined)
set_target_properties(rotbeam_shared PROPERTIES OUTPUT_NAME rotbeam VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})

# ---- the command-line tool ---------------------------------------------------------------
# The program links the library and what every command needs; plotting (PLplot), MPI and .mat
# output (libmatio, with HDF5, curl and TLS behind it) are modules opened with dlopen by the
# commands that use them (cli/module.h): `rotbeam version` maps 11 shared libraries, not 66.
# The modules take the program's symbols (atomic_file_*, rb_*) from its dynamic symbol table
# (ENABLE_EXPORTS), so the program holds every object of the library.
file(GLOB ROTBEAM_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
# the plotting module: the cli/plot_*.c files that use PLplot (the others stay in the program)
file(GLOB ROTBEAM_PLOT_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/plot_*.c)
set(ROTBEAM_PLOT_MODULE_SOURCES "")
foreach(f ${ROTBEAM_PLOT_FILES})
  file(STRINGS ${f} _uses_plplot REGEX "^#include <plplot\\.h>")
  if(_uses_plplot)
    list(APPEND ROTBEAM_PLOT_MODULE_SOURCES ${f})
  endif()
endforeach()
list(REMOVE_ITEM ROTBEAM_CLI_SOURCES ${ROTBEAM_PLOT_MODULE_SOURCES} ${PROJECT_SOURCE_DIR}/cli/mpi_module.c
     ${PROJECT_SOURCE_DIR}/cli/mat_module.c ${PROJECT_SOURCE_DIR}/cli/module_id.c)
add_executable(rotbeam_cli ${ROTBEAM_CLI_SOURCES} $<TARGET_OBJECTS:rotbeam_objects>)
# cli/csv.c rounds with llrintl: one x87 fistp instead of a libm call when it need not set errno
set_source_files_properties(${PROJECT_SOURCE_DIR}/cli/csv.c PROPERTIES COMPILE_OPTIONS -fno-math-errno)
set_target_properties(rotbeam_cli PROPERTIES OUTPUT_NAME rotbeam ENABLE_EXPORTS ON)
target_compile_definitions(rotbeam_cli PRIVATE _DEFAULT_SOURCE)
target_compile_options(rotbeam_cli PRIVATE ${ROTBEAM_WARN})
target_include_directories(rotbeam_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/include)
# Where the program looks for its modules: next to itself (build tree), then relative to itself
# (install tree: bin/../lib/rotbeam), then the configured install libdir.
file(RELATIVE_PATH ROTBEAM_MODULE_RELDIR "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_LIBDIR}/rotbeam")
set(ROTBEAM_MODULE_DEFS ROTBEAM_MODULE_VERSION="${PROJECT_VERSION}")
target_compile_definitions(rotbeam_cli PRIVATE ${ROTBEAM_MODULE_DEFS}
  ROTBEAM_MODULE_RELDIR="${ROTBEAM_MODULE_RELDIR}"
  ROTBEAM_MODULE_DIR_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/rotbeam")
# OpenMP: `rotbeam paper` runs its independent simulations in parallel (the library is
# thread-safe); OpenBLAS only for <cblas.h> (openblas_set_num_threads).
find_package(OpenMP REQUIRED COMPONENTS C)
# Start-up (README, "What the program loads"): the program links LAPACKE and OpenBLAS statically
# (liblapacke.a, libopenblas.a, kept out of its dynamic symbol table). Mapping and relocating the
# shared libopenblas.so.0 (36 MB, 15 000 symbols) costs ~4 ms at every start, and the shared
# liblapacke.so.3 maps Debian's separate liblapack.so.3 (7 MB), libblas.so.3 and libtmglib as
# well (~3 ms). The library (librotbeam.a/.so) keeps the shared ones. ROTBEAM_STATIC_BLAS=OFF
# (or no static archives found): the program links the shared ones too.
option(ROTBEAM_STATIC_BLAS "Link the program with the static liblapacke.a and libopenblas.a" ON)
set(ROTBEAM_CLI_DEPS ${ROTBEAM_LIB_DEPS} PkgConfig::OPENBLAS)
if(ROTBEAM_STATIC_BLAS)
  find_library(ROTBEAM_LAPACKE_STATIC NAMES liblapacke.a HINTS ${LAPACKE_LIBRARY_DIRS})
  find_library(ROTBEAM_OPENBLAS_STATIC NAMES libopenblas.a HINTS ${OPENBLAS_LIBRARY_DIRS} NO_DEFAULT_PATH)
  find_library(ROTBEAM_GFORTRAN NAMES gfortran libgfortran.so.5)
endif()
if(ROTBEAM_STATIC_BLAS AND ROTBEAM_LAPACKE_STATIC AND ROTBEAM_OPENBLAS_STATIC AND ROTBEAM_GFORTRAN)
  list(REMOVE_ITEM ROTBEAM_CLI_DEPS PkgConfig::LAPACKE PkgConfig::OPENBLAS)
  list(APPEND ROTBEAM_CLI_DEPS ${ROTBEAM_LAPACKE_STATIC} ${ROTBEAM_OPENBLAS_STATIC} ${ROTBEAM_GFORTRAN} Threads::Threads)
  find_package(Threads REQUIRED)
  target_include_directories(rotbeam_cli PRIVATE ${LAPACKE_INCLUDE_DIRS} ${OPENBLAS_INCLUDE_DIRS})
  target_link_options(rotbeam_cli PRIVATE -Wl,--exclude-libs,liblapacke.a:libopenblas.a)
  message(STATUS "rotbeam: the program links liblapacke.a and libopenblas.a statically")
endif()
# The program's other dependencies, statically as well when their archives are there
# (ROTBEAM_STATIC_DEPS, default ON): SUNDIALS IDA + NVECTOR_SERIAL, inih, libgfortran +
# libquadmath (behind OpenBLAS) and libgomp (the OpenMP runtime; the program is compiled with
# -fopenmp and links libgomp.a instead of OpenMP::OpenMP_C's shared one). Loading and relocating
# them cost ~0.8 ms of every start (`rotbeam version` 2.9 -> 2.1 ms on the 2-core VM); libnlopt
# ships no archive and stays shared, as do libc and libm. Their symbols stay out of the
# program's dynamic symbol table (the modules take only atomic_file_* and rb_* from it).
option(ROTBEAM_STATIC_DEPS "Link the program with the static SUNDIALS, inih, gfortran and gomp archives" ON)
set(ROTBEAM_OPENMP OpenMP::OpenMP_C)
if(ROTBEAM_STATIC_DEPS AND ROTBEAM_STATIC_BLAS AND ROTBEAM_LAPACKE_STATIC AND ROTBEAM_OPENBLAS_STATIC
   AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libgfortran.a OUTPUT_VARIABLE _gfortran_a OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libquadmath.a OUTPUT_VARIABLE _quadmath_a OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libgomp.a OUTPUT_VARIABLE _gomp_a OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_library(ROTBEAM_IDA_STATIC NAMES libsundials_ida.a)
  find_library(ROTBEAM_NVECSERIAL_STATIC NAMES libsundials_nvecserial.a)
  find_library(ROTBEAM_INIH_STATIC NAMES libinih.a HINTS ${INIH_LIBRARY_DIRS})
  if(IS_ABSOLUTE "${_gfortran_a}" AND IS_ABSOLUTE "${_quadmath_a}" AND IS_ABSOLUTE "${_gomp_a}"
     AND ROTBEAM_IDA_STATIC AND ROTBEAM_NVECSERIAL_STATIC AND ROTBEAM_INIH_STATIC)
    list(REMOVE_ITEM ROTBEAM_CLI_DEPS SUNDIALS::ida SUNDIALS::nvecserial PkgConfig::INIH ${ROTBEAM_GFORTRAN})
    list(APPEND ROTBEAM_CLI_DEPS ${ROTBEAM_IDA_STATIC} ${ROTBEAM_NVECSERIAL_STATIC} ${ROTBEAM_INIH_STATIC}
         ${_gfortran_a} ${_quadmath_a})
    set(ROTBEAM_OPENMP ${_gomp_a} Threads::Threads)
    target_compile_options(rotbeam_cli PRIVATE ${OpenMP_C_FLAGS})
    target_include_directories(rotbeam_cli PRIVATE ${INIH_INCLUDE_DIRS})
    target_link_options(rotbeam_cli PRIVATE
      -Wl,--exclude-libs,libsundials_ida.a:libsundials_nvecserial.a:libinih.a:libgfortran.a:libquadmath.a:libgomp.a)
    message(STATUS "rotbeam: the program links SUNDIALS, inih, gfortran, quadmath and gomp statically")
  endif()
endif()
target_link_libraries(rotbeam_cli PRIVATE ${ROTBEAM_CLI_DEPS} ${ROTBEAM_OPENMP}
                      ${CMAKE_DL_LIBS} m)
# rotbeam_module(TARGET NAME SOURCES...): the module NAME.so of the program (cli/module.h).
function(rotbeam_module target name)
  add_library(${target} MODULE ${ARGN} ${PROJECT_SOURCE_DIR}/cli/module_id.c)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name})
  target_compile_definitions(${target} PRIVATE _DEFAULT_SOURCE ${ROTBEAM_MODULE_DEFS})
  target_compile_options(${target} PRIVATE ${ROTBEAM_WARN})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/include)
  # its own functions call each other, not the program's stubs of the same names (cli/plotting.c)
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic)
  add_dependencies(rotbeam_cli ${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/rotbeam)
endfunction()
rotbeam_module(rotbeam_plot_module rotbeam-plot ${ROTBEAM_PLOT_MODULE_SOURCES})
target_link_libraries(rotbeam_plot_module PRIVATE PkgConfig::PLPLOT m)
rotbeam_module(rotbeam_mat_module rotbeam-mat ${PROJECT_SOURCE_DIR}/cli/mat_module.c)
target_link_libraries(rotbeam_mat_module PRIVATE PkgConfig::MATIO)
# MPI (OpenMPI): `mpirun -np P rotbeam sweep ...` spreads the cases over the ranks. MPI is
# initialised only when the process was started by an MPI launcher (see cli/cmd_sweep.c), so a
# plain `rotbeam` never touches it (nor loads it: the module rotbeam-mpi.so). ROTBEAM_MPI=OFF
# (or no MPI found) builds without it.
option(ROTBEAM_MPI "Build rotbeam sweep with MPI support (OpenMPI)" ON)
if(ROTBEAM_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(ROTBEAM_MPI AND MPI_C_FOUND)
  rotbeam_module(rotbeam_mpi_module rotbeam-mpi ${PROJECT_SOURCE_DIR}/cli/mpi_module.c)
  target_link_libraries(rotbeam_mpi_module PRIVATE MPI::MPI_C)
  target_compile_definitions(rotbeam_cli PRIVATE ROTBEAM_HAVE_MPI=1)
  set(ROTBEAM_HAVE_MPI ON)
  set(ROTBEAM_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  set(ROTBEAM_HAVE_MPI OFF)
  set(ROTBEAM_MPIEXEC "")
endif()

# ---- install: library, header, pkg-config file, CLI ----------------------------------------
configure_file(${PROJECT_SOURCE_DIR}/cmake/rotbeam.pc.in ${PROJECT_BINARY_DIR}/rotbeam.pc @ONLY)
install(TARGETS rotbeam rotbeam_shared rotbeam_cli
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/rotbeam.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the Python package (python/rotbeam: ctypes on librotbeam.so.0) ------------------------
# Installed where Debian's /usr/bin/python3 looks: <prefix>/lib/python3/dist-packages for the
# prefix /usr, else <prefix>/lib/python3.X/dist-packages (/usr/local: on its sys.path); the
# package records the library's path relative to itself (rotbeam/_install.py).
set(ROTBEAM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with NumPy (Debian's; tests, examples)")
option(ROTBEAM_INSTALL_PYTHON "Install the Python package with the library" ON)
if(ROTBEAM_INSTALL_PYTHON AND NOT DEFINED ROTBEAM_PYTHON_INSTALL_DIR)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(ROTBEAM_PYTHON_INSTALL_DIR lib/python3/dist-packages)
  else()
    execute_process(COMMAND ${ROTBEAM_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                    OUTPUT_VARIABLE _py_ver OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _py_rc)
    if(NOT _py_rc EQUAL 0)
      set(_py_ver 3)
    endif()
    set(ROTBEAM_PYTHON_INSTALL_DIR lib/python${_py_ver}/dist-packages)
  endif()
endif()
if(ROTBEAM_INSTALL_PYTHON)
  file(RELATIVE_PATH _rel_lib "/p/${ROTBEAM_PYTHON_INSTALL_DIR}/rotbeam"
       "/p/${CMAKE_INSTALL_LIBDIR}/librotbeam.so.${PROJECT_VERSION_MAJOR}")
  file(WRITE ${PROJECT_BINARY_DIR}/python/_install.py
       "# Written by cmake --install: the shared library, relative to this package.\nLIBRARY = \"${_rel_lib}\"\n")
  file(GLOB ROTBEAM_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/rotbeam/*.py)
  install(FILES ${ROTBEAM_PY_SOURCES} ${PROJECT_BINARY_DIR}/python/_install.py
          DESTINATION ${ROTBEAM_PYTHON_INSTALL_DIR}/rotbeam)
endif()

# ---- fuzzing (libFuzzer; off by default, needs clang; see fuzz/README.md) ------------------
option(ROTBEAM_FUZZ "Build the libFuzzer targets fuzz_model and fuzz_set (clang only)" OFF)
if(ROTBEAM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROTBEAM_FUZZ=ON needs clang: configure with -DCMAKE_C_COMPILER=clang")
  endif()
  add_subdirectory(fuzz)
endif()

# ---- tests and benchmarks ----------------------------------------------------------------
if(ROTBEAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROTBEAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
