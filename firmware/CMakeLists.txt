# The hardware-independent control core: headers under include/wam/core, templated on the
# scalar, plus the translation units that instantiate them for double and float (one each) with
# Eigen's heap disabled. No include path to board/, host_sim/ or any OS header.
include(GNUInstallDirs)

add_library(wam_core STATIC src/instantiate_double.cpp src/instantiate_float.cpp src/instantiate_can.cpp)
add_library(wam::core ALIAS wam_core)
target_include_directories(wam_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wam_core PUBLIC Eigen3::Eigen)
target_compile_features(wam_core PUBLIC cxx_std_17)
# The firmware configuration: any heap allocation by Eigen in the core is an error.
target_compile_definitions(wam_core PRIVATE EIGEN_NO_MALLOC)
set_target_properties(wam_core PROPERTIES EXPORT_NAME core)
wam_warnings(wam_core)

# The same instantiations without exceptions or RTTI, as the MCU image is built: the core must
# compile that way (nothing links this object; building it is the check), for a host-only
# developer. Cross builds are built that way throughout, so they skip it, and so do the presets
# CI runs beside them (release, asan): the four MCU presets compile the same files with
# -fno-exceptions -fno-rtti, and the host copy cost 106 s of compiler time (297 s under ASan).
option(WAM_CHECK_NOEXCEPT "Compile the core once more with -fno-exceptions -fno-rtti (a host check)" ON)
if(NOT CMAKE_CROSSCOMPILING AND WAM_CHECK_NOEXCEPT)
  add_library(wam_core_noexcept_check OBJECT src/instantiate_double.cpp src/instantiate_float.cpp src/instantiate_can.cpp)
  target_link_libraries(wam_core_noexcept_check PRIVATE Eigen3::Eigen)
  target_include_directories(wam_core_noexcept_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_definitions(wam_core_noexcept_check PRIVATE EIGEN_NO_MALLOC)
  target_compile_options(wam_core_noexcept_check PRIVATE -fno-exceptions -fno-rtti)
  wam_warnings(wam_core_noexcept_check)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS wam_core EXPORT wamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The self-test's comparison (app/selftest.h) is the project's own test code, not API.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "selftest.h" EXCLUDE)
install(EXPORT wamTargets NAMESPACE wam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wam)
configure_package_config_file(wamConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/wamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wam)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wamConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wamConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/wamConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wam)
