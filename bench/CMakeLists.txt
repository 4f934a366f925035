file(GLOB ROTBEAM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${ROTBEAM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_definitions(${name} PRIVATE _DEFAULT_SOURCE)
  target_compile_options(${name} PRIVATE ${ROTBEAM_WARN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE rotbeam PkgConfig::LAPACKE PkgConfig::OPENBLAS m)
  # the library is static by default: its private dependencies come along
  target_link_libraries(${name} PRIVATE SUNDIALS::ida SUNDIALS::nvecserial)
endforeach()

# bench_sweep runs the CLI (and mpiexec when the build has MPI) as child processes.
target_compile_definitions(bench_sweep PRIVATE ROTBEAM_CLI="$<TARGET_FILE:rotbeam_cli>"
                           ROTBEAM_MPIEXEC="${ROTBEAM_MPIEXEC}")
add_dependencies(bench_sweep rotbeam_cli)
# bench_sim times the CLI process against the library (issue 10: CLI overhead).
target_compile_definitions(bench_sim PRIVATE ROTBEAM_CLI="$<TARGET_FILE:rotbeam_cli>")
add_dependencies(bench_sim rotbeam_cli)
# ... and formats rows with the CLI's own csv_write_row (the CLI's cost split into its parts).
target_sources(bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/cli/csv.c)
target_include_directories(bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/cli)
set_source_files_properties(${PROJECT_SOURCE_DIR}/cli/csv.c DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                            PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# bench_arkode (issue 10): SUNDIALS ARKODE's ESDIRK methods against Radau on rotbeam's own residual
# (internal headers from src/, the static library's internal functions).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode nvecserial sunmatrixband sunlinsolband)
target_link_libraries(bench_arkode PRIVATE SUNDIALS::arkode SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband)
