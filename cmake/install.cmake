# cmake --install: the libraries and their headers (include/clearway/...), the package config that lets
# another project say find_package(clearway CONFIG) and link clearway::<name>, and, with the game, the
# clearway executable in bin/ with its assets in share/clearway/ (where assets_dir() looks for an
# installed program; the vehicles' and props' models are generated in memory, so assets/ is all it needs).
include(CMakePackageConfigHelpers)

get_property(clearway_libraries GLOBAL PROPERTY CLEARWAY_LIBRARIES)
install(TARGETS ${clearway_libraries} EXPORT clearwayTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(root engine systems game)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${root}/clearway DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

set(clearway_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/clearway)
install(EXPORT clearwayTargets NAMESPACE clearway:: DESTINATION ${clearway_cmake_dir})
set(CLEARWAY_ASSETS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/clearway)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/clearwayConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/clearwayConfig.cmake INSTALL_DESTINATION ${clearway_cmake_dir}
                              PATH_VARS CLEARWAY_ASSETS_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/clearwayConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/clearwayConfig.cmake ${PROJECT_BINARY_DIR}/clearwayConfigVersion.cmake
        DESTINATION ${clearway_cmake_dir})

# The shaders, scenes, roads and vehicle definitions: the game libraries need them too.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CLEARWAY_ASSETS_INSTALL_DIR})
if(CLEARWAY_BUILD_GAME)
  install(TARGETS clearway RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
