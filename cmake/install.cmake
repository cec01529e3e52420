# `cmake --install`: the library, its headers and CMake package (find_package(magadcs) gives
# magadcs::magadcs), the command line, and the example scenarios, in the GNUInstallDirs places:
#   lib/libmagadcs.a, include/magadcs/..., lib/cmake/magadcs/, bin/magadcs,
#   share/magadcs/examples/. The Python module and the man pages add theirs (python/, man/).
# Nothing installed reads the source tree at run time: the field models and the report script
# are compiled into the library.
include(CMakePackageConfigHelpers)
set(MAGADCS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/magadcs" CACHE STRING
    "Where the CMake package files go, relative to the prefix")

# What code that links the installed library must share with it:
#  - the instruction set: Eigen's fixed-size types are aligned for the widest vectors the
#    compiler may use (16, 32 or 64 bytes), so the structs of the API have one layout per
#    -march; a user's code built without -march=native would disagree with the library;
#  - link-time optimisation: a Release archive holds GCC's intermediate code, which the
#    user's link compiles (GCC with its linker plugin, as Debian's).
if(MAGADCS_NATIVE)
  target_compile_options(magadcs INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
if(CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  target_link_options(magadcs INTERFACE $<INSTALL_INTERFACE:-flto=auto>)
endif()

install(TARGETS magadcs EXPORT magadcsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/magadcs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/magadcs/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/magadcs)
install(EXPORT magadcsTargets NAMESPACE magadcs:: DESTINATION ${MAGADCS_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/magadcsConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/magadcsConfig.cmake
                              INSTALL_DESTINATION ${MAGADCS_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API
write_basic_package_version_file(${PROJECT_BINARY_DIR}/magadcsConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/magadcsConfig.cmake ${PROJECT_BINARY_DIR}/magadcsConfigVersion.cmake
        DESTINATION ${MAGADCS_INSTALL_CMAKEDIR})

install(TARGETS magadcs_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/magadcs/examples
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.tle" PATTERN "*.txt" PATTERN "*.csv" PATTERN "*.md" PATTERN "*.py"
        PATTERN "CMakeLists.txt" EXCLUDE)
