cw_test(cw_test_visibility gfx culling_test.cpp)
target_link_libraries(cw_test_visibility PRIVATE cw_visibility cw_assets PkgConfig::EPOXY)
