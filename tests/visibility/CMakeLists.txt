cw_test(cw_test_visibility gfx culling_test.cpp)
target_link_libraries(cw_test_visibility PRIVATE cw_visibility cw_assets PkgConfig::EPOXY)

# The adaptive parts as pure functions: look-ahead, threshold bands, n_av, the budget controller.
cw_test(cw_test_adaptive unit adaptive_test.cpp)
target_link_libraries(cw_test_adaptive PRIVATE cw_visibility)

# The image metrics on synthetic pairs with known answers: pixel_error, colour MAE, luminance, SSIM.
cw_test(cw_test_image_error unit image_error_test.cpp)
target_link_libraries(cw_test_image_error PRIVATE cw_visibility)
