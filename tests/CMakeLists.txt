find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# cw_test(NAME LABEL sources...): one GoogleTest binary linked to cw_core, each test case registered with
# ctest under LABEL ("unit" tests also run in the sanitizer build). Link further targets as needed.
function(cw_test name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE cw_core cw_options GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${label})
  if(label STREQUAL "unit")
    set_property(GLOBAL APPEND PROPERTY CW_UNIT_TEST_TARGETS ${name})
  endif()
endfunction()

# cw_bench(NAME sources...): a Google Benchmark binary in build/bench/, built and run by `make bench` only.
find_package(benchmark CONFIG REQUIRED)
add_custom_target(benchmarks)
function(cw_bench name)
  add_executable(${name} EXCLUDE_FROM_ALL ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE cw_core cw_options benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(benchmarks ${name})
endfunction()

cw_test(cw_test_ecs unit
  ecs/entity_test.cpp
  ecs/sparse_set_test.cpp
  ecs/world_test.cpp
  ecs/view_test.cpp
  ecs/group_test.cpp
  ecs/command_buffer_test.cpp
  ecs/randomized_test.cpp
  ecs/schedule_test.cpp
  ecs/fixed_step_test.cpp
  ecs/state_hash_test.cpp
)

# Running a program without a shell (platform/process.hpp); hostile JSON through the one reading path
# and every file that takes it (platform/json_text.hpp).
cw_test(cw_test_platform unit platform/process_test.cpp platform/json_text_test.cpp platform/workers_test.cpp)
target_link_libraries(cw_test_platform PRIVATE cw_game)
target_include_directories(cw_test_platform PRIVATE ${PROJECT_SOURCE_DIR}/game)

cw_test(cw_test_gfx gfx gfx/headless_test.cpp)
target_link_libraries(cw_test_gfx PRIVATE cw_gfx cw_game PkgConfig::EPOXY)

# The game executable end to end: the headless demo writes its frame, and bad arguments are refused.
add_test(NAME clearway_headless_demo
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/demo_out
          -P ${CMAKE_CURRENT_SOURCE_DIR}/game/headless_demo_test.cmake)
set_tests_properties(clearway_headless_demo PROPERTIES LABELS game)
# What the command line refuses: recordings that check nothing, no frames, a screenshot past the end.
cw_test(cw_test_cli_refusals game game/cli_refusals_test.cpp)
target_link_libraries(cw_test_cli_refusals PRIVATE cw_game)
target_compile_definitions(cw_test_cli_refusals PRIVATE CW_CLEARWAY_EXE="$<TARGET_FILE:clearway>")
add_dependencies(cw_test_cli_refusals clearway)

# The scripted driver at the wheel (clearway demo --driver scripted), and its refusal outside demo.
add_test(NAME clearway_demo_scripted_driver
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scripted_out
          -P ${CMAKE_CURRENT_SOURCE_DIR}/game/scripted_demo_test.cmake)
set_tests_properties(clearway_demo_scripted_driver PROPERTIES LABELS game)
add_test(NAME clearway_play_refuses_a_driver COMMAND clearway play --driver scripted)
set_tests_properties(clearway_play_refuses_a_driver PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "--driver: only 'clearway demo' takes a driver")
foreach(scene highway hills town)
  add_test(NAME clearway_algorithms_draw_the_same_frame_${scene}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DSCENE=${scene} -DFRAMES=30
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/algorithms_out/${scene}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/game/algorithms_same_image.cmake)
  set_tests_properties(clearway_algorithms_draw_the_same_frame_${scene} PROPERTIES LABELS game)
endforeach()
# The culling benchmark, briefly: schema and sanity of results.json, on both thesis scenes.
# Hills runs the plan twice (--repeat 2), so the rounds are checked too.
foreach(scene highway hills)
  set(repeat 1)
  if(scene STREQUAL "hills")
    set(repeat 2)
  endif()
  add_test(NAME clearway_bench_culling_${scene}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DSCENE=${scene} -DREPEAT=${repeat}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_culling/${scene}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/game/bench_culling_test.cmake)
  set_tests_properties(clearway_bench_culling_${scene} PROPERTIES LABELS game)
endforeach()
# The plots: drawn by gnuplot without a shell, into a folder whose name would run commands in one.
add_test(NAME clearway_bench_culling_plots_without_a_shell
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_plots
          -P ${CMAKE_CURRENT_SOURCE_DIR}/game/bench_plots_test.cmake)
set_tests_properties(clearway_bench_culling_plots_without_a_shell PROPERTIES LABELS game)
add_test(NAME clearway_bench_rejects_unknown_algorithm COMMAND clearway bench culling --algorithms chc,chc+)
set_tests_properties(clearway_bench_rejects_unknown_algorithm PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "--algorithms: expected none, vfc, .* or oracle, got 'chc\\+'")
add_test(NAME clearway_bench_rejects_zero_rounds COMMAND clearway bench culling --repeat 0)
set_tests_properties(clearway_bench_rejects_zero_rounds PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "--repeat: expected a whole number from 1 to 100, got '0'")
add_test(NAME clearway_rejects_unknown_algorithm COMMAND clearway --headless --algorithm chc+)
set_tests_properties(clearway_rejects_unknown_algorithm PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "--algorithm: expected none, vfc, stop-and-wait, chc, chc\\+\\+, adaptive or oracle")
add_test(NAME clearway_rejects_bad_resolution COMMAND clearway --headless --resolution 12by7)
set_tests_properties(clearway_rejects_bad_resolution PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "--resolution: expected WIDTHxHEIGHT")
add_test(NAME clearway_demo_command_runs_headless COMMAND clearway demo --headless --frames 3 --resolution 160x90
  --road ${PROJECT_SOURCE_DIR}/assets/roads/hills.xodr --out ${CMAKE_CURRENT_BINARY_DIR}/demo_command)
set_tests_properties(clearway_demo_command_runs_headless PROPERTIES LABELS game PASS_REGULAR_EXPRESSION "wrote .*smoke.png")
add_test(NAME clearway_demo_writes_a_frame_every_second COMMAND clearway demo --headless --seconds 2
  --resolution 160x90 --scene hills --out ${CMAKE_CURRENT_BINARY_DIR}/demo_seconds)
set_tests_properties(clearway_demo_writes_a_frame_every_second PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "demo summary: [0-9]+ m driven in 2 s.*wrote .*second_0001.png.*wrote .*second_0002.png")
add_test(NAME clearway_rejects_unknown_command COMMAND clearway drive)
set_tests_properties(clearway_rejects_unknown_command PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "unknown command 'drive'; expected play, demo, replay, bench or soak")
add_test(NAME clearway_help COMMAND clearway --help)
set_tests_properties(clearway_help PROPERTIES LABELS game PASS_REGULAR_EXPRESSION "Usage: clearway \\[OPTIONS\\] \\[SUBCOMMAND\\].*Subcommands:.*replay.*bench.*soak")
# Every command the README names answers --help (exit 0, its usage on stdout).
add_test(NAME clearway_replay_help COMMAND clearway replay --help)
set_tests_properties(clearway_replay_help PROPERTIES LABELS game PASS_REGULAR_EXPRESSION "Usage: clearway replay \\[OPTIONS\\] \\[FILE\\].*--any-build")
add_test(NAME clearway_moved_or_installed_finds_its_assets
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DASSETS=${PROJECT_SOURCE_DIR}/assets
          -DBUILD=${CMAKE_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/relocated
          -P ${CMAKE_CURRENT_SOURCE_DIR}/game/relocated_test.cmake)
set_tests_properties(clearway_moved_or_installed_finds_its_assets PROPERTIES LABELS game)
add_test(NAME clearway_version_names_the_build COMMAND clearway --version)
set_tests_properties(clearway_version_names_the_build PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "^clearway [0-9]+\\.[0-9]+\\.[0-9]+ \\(build ([0-9a-f]+(\\+[0-9a-f]+)?|src-[0-9a-f]+)\\)")
add_test(NAME clearway_bench_culling_help COMMAND clearway bench culling --help)
set_tests_properties(clearway_bench_culling_help PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "Usage: clearway bench culling \\[OPTIONS\\].*--oracle-thresholds")
add_test(NAME clearway_bench_physics_help COMMAND clearway bench physics --help)
set_tests_properties(clearway_bench_physics_help PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "Usage: clearway bench physics \\[OPTIONS\\].*--repeats")
add_test(NAME clearway_bench_traffic_help COMMAND clearway bench traffic --help)
set_tests_properties(clearway_bench_traffic_help PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "Usage: clearway bench traffic \\[OPTIONS\\].*--hour-cars")
# Small runs of the two system benchmarks through the main binary: they write their tables, and the
# traffic run checks every step for collisions and NaN.
# 2,500 cars are enough for the poses' second timing to use both of its threads.
add_test(NAME clearway_bench_traffic_runs COMMAND clearway bench traffic --sizes 300,2500 --steps 20 --threads 2
  --hour-seconds 5 --hour-cars 100 --out ${CMAKE_CURRENT_BINARY_DIR}/bench_traffic)
set_tests_properties(clearway_bench_traffic_runs PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION " 2 thr\\.  \\| on  2 thr\\..*\n +2500 \\|.*collisions 0, NaN steps 0.*wrote .*traffic.csv")
# 10,000 AI cars on the ring for a simulated minute (7,200 steps, a few seconds): no AI-AI collision and no
# NaN at any step. A correctness run, not a timing.
add_test(NAME clearway_traffic_10000_cars_drive_a_minute_without_collision COMMAND clearway bench traffic
  --sizes 300 --steps 20 --hour-seconds 60 --hour-cars 10000 --out ${CMAKE_CURRENT_BINARY_DIR}/bench_traffic_10k)
set_tests_properties(clearway_traffic_10000_cars_drive_a_minute_without_collision PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "long run: 10000 cars, 60 simulated s \\(7200 steps\\)[^\n]*: collisions 0, NaN steps 0")
# The soak (make soak drives 30 minutes) for a tenth of a minute: its checks run and report soundness.
add_test(NAME clearway_soak_help COMMAND clearway soak --help)
set_tests_properties(clearway_soak_help PROPERTIES LABELS game PASS_REGULAR_EXPRESSION "Usage: clearway soak \\[OPTIONS\\].*--max-growth")
add_test(NAME clearway_soak_runs COMMAND clearway soak --minutes 0.1)
set_tests_properties(clearway_soak_runs PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "720 steps, NaN steps 0, AI collisions 0.*: sound")
add_test(NAME clearway_bench_physics_runs COMMAND clearway bench physics --quick
  --out ${CMAKE_CURRENT_BINARY_DIR}/bench_physics)
set_tests_properties(clearway_bench_physics_runs PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "wrote .*physics.csv, .*physics_targets.csv")
add_test(NAME clearway_bench_rejects_an_unknown_benchmark COMMAND clearway bench render)
set_tests_properties(clearway_bench_rejects_an_unknown_benchmark PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "expected 'bench culling', 'bench physics' or 'bench traffic', got 'render'")
add_test(NAME clearway_bench_names_the_benchmarks COMMAND clearway bench)
set_tests_properties(clearway_bench_names_the_benchmarks PROPERTIES LABELS game
  PASS_REGULAR_EXPRESSION "expected 'bench culling', 'bench physics' or 'bench traffic', got nothing")

# A real window under a virtual X server (Xvfb), when xvfb-run is installed (make test installs it).
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME clearway_window_under_xvfb
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:clearway> --frames 5 --resolution 640x360
            --screenshot ${CMAKE_CURRENT_BINARY_DIR}/window.png)
  set_tests_properties(clearway_window_under_xvfb PROPERTIES LABELS game
    PASS_REGULAR_EXPRESSION "GLFW window.*wrote" ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")
  # Record a drive in a window, then replay it headless: every state hash must match.
  add_test(NAME clearway_play_records_a_drive
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:clearway> play --scene hills --frames 300
            --resolution 320x180 --no-hud --record ${CMAKE_CURRENT_BINARY_DIR}/drive.cwrec)
  set_tests_properties(clearway_play_records_a_drive PROPERTIES LABELS game FIXTURES_SETUP recorded_drive
    PASS_REGULAR_EXPRESSION "recorded [0-9]+ steps" ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")
  add_test(NAME clearway_replay_reproduces_the_recorded_drive
    COMMAND clearway replay ${CMAKE_CURRENT_BINARY_DIR}/drive.cwrec --headless --resolution 160x90
            --out ${CMAKE_CURRENT_BINARY_DIR}/replay_out)
  set_tests_properties(clearway_replay_reproduces_the_recorded_drive PROPERTIES LABELS game
    FIXTURES_REQUIRED recorded_drive PASS_REGULAR_EXPRESSION "replayed, [1-9][0-9]* of [1-9][0-9]* state hashes match"
    FAIL_REGULAR_EXPRESSION "diverged")
  add_test(NAME clearway_replay_checks_the_build_and_reads_a_drive_cut_short
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DRECORDING=${CMAKE_CURRENT_BINARY_DIR}/drive.cwrec
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/replay_build -P ${CMAKE_CURRENT_SOURCE_DIR}/game/replay_build_test.cmake)
  set_tests_properties(clearway_replay_checks_the_build_and_reads_a_drive_cut_short PROPERTIES LABELS game
    FIXTURES_REQUIRED recorded_drive)
  add_test(NAME clearway_bench_culling_replays_a_recording
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DRECORDING=${CMAKE_CURRENT_BINARY_DIR}/drive.cwrec
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_culling/replay -P ${CMAKE_CURRENT_SOURCE_DIR}/game/bench_replay_test.cmake)
  set_tests_properties(clearway_bench_culling_replays_a_recording PROPERTIES LABELS game
    FIXTURES_REQUIRED recorded_drive)
endif()
add_test(NAME clearway_replay_refuses_a_missing_recording COMMAND clearway replay no_such_file.cwrec --headless)
set_tests_properties(clearway_replay_refuses_a_missing_recording PROPERTIES LABELS game WILL_FAIL TRUE)

add_subdirectory(bench)
add_subdirectory(fuzz)
# Test folders of the systems, mirroring systems/.
foreach(system spatial render assets road visibility physics traffic input hud)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${system}/CMakeLists.txt)
    add_subdirectory(${system})
  endif()
endforeach()

# Scenes: shipped scene files, validation, and every scene and esmini road rendered headless.
cw_test(cw_test_scenes gfx game/scene_test.cpp)
target_link_libraries(cw_test_scenes PRIVATE cw_game PkgConfig::EPOXY)
target_compile_definitions(cw_test_scenes PRIVATE CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                  CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# The game's default content (vehicles, props) and the .glb files the build generates from it.
cw_test(cw_test_content unit game/content_test.cpp)
target_link_libraries(cw_test_content PRIVATE cw_content)
add_dependencies(cw_test_content default_assets)
target_compile_definitions(cw_test_content PRIVATE CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                   CW_GENERATED_ASSETS="${CMAKE_BINARY_DIR}/assets"
                                                   CW_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                                                   CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# Conservative algorithms on the shipped scenes: 300 frames each, ids and colour equal to `none`.
cw_test(cw_test_exactness gfx game/exactness_test.cpp)
target_link_libraries(cw_test_exactness PRIVATE cw_game PkgConfig::EPOXY)

# The error metrics' positive controls on real scene frames: a dropped car, a moved fog, and the
# reference drawn as `none` whatever the culler did.
cw_test(cw_test_metric_controls gfx game/metric_controls_test.cpp)
target_link_libraries(cw_test_metric_controls PRIVATE cw_game PkgConfig::EPOXY)

# The game at the wheel: spawn, 3 minutes of scripted human-like driving per scene, and the recorded
# drive that once threw the car off the road.
cw_test(cw_test_driving gfx game/driving_test.cpp)
target_link_libraries(cw_test_driving PRIVATE cw_game PkgConfig::EPOXY)
target_compile_definitions(cw_test_driving PRIVATE CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# The player's car in a scene with the real systems: scripted controls, reset, cameras.
cw_test(cw_test_player gfx game/player_test.cpp)
target_link_libraries(cw_test_player PRIVATE cw_game PkgConfig::EPOXY)
target_compile_definitions(cw_test_player PRIVATE CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                  CW_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# Record and replay: a recorded drive with traffic replays bit-exactly; changed inputs and other versions
# are caught.
cw_test(cw_test_replay gfx game/replay_test.cpp)
target_compile_definitions(cw_test_replay PRIVATE CW_GAME_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/game/data")
target_link_libraries(cw_test_replay PRIVATE cw_game PkgConfig::EPOXY)

# The frame loop every driver of a scene shares (no GL: a frame is a callback).
cw_test(cw_test_frame_loop game game/frame_loop_test.cpp)
target_link_libraries(cw_test_frame_loop PRIVATE cw_game)

# The pipeline table and the schedules built from it, in every scene mode.
cw_test(cw_test_pipeline gfx game/pipeline_test.cpp)
target_link_libraries(cw_test_pipeline PRIVATE cw_game PkgConfig::EPOXY)
target_compile_definitions(cw_test_pipeline PRIVATE CW_README="${PROJECT_SOURCE_DIR}/README.md")

# The play loop headless with scripted HUD actions: the traffic slider, the menu's restart, settings.
cw_test(cw_test_play gfx game/play_test.cpp)
target_link_libraries(cw_test_play PRIVATE cw_game PkgConfig::EPOXY)

# Checkpoints and lap times: the timer's rules, and the hills course timed at a known speed.
# The culling benchmark's verdict on its targets: plain arithmetic on run summaries, no GL.
cw_test(cw_test_bench_targets unit game/bench_targets_test.cpp ${PROJECT_SOURCE_DIR}/game/clearway/game/bench_targets.cpp)
target_include_directories(cw_test_bench_targets PRIVATE ${PROJECT_SOURCE_DIR}/game)

cw_test(cw_test_laps gfx game/lap_timer_test.cpp)
target_link_libraries(cw_test_laps PRIVATE cw_game PkgConfig::EPOXY)

# The top-down culling view and the wireframe boxes.
cw_test(cw_test_culling_view gfx game/culling_view_test.cpp)
target_link_libraries(cw_test_culling_view PRIVATE cw_game PkgConfig::EPOXY)

# unit_tests: every binary of the tests labelled unit, and nothing else (make test SANITIZE=1 builds only
# these, since it runs only them).
get_property(unit_test_targets GLOBAL PROPERTY CW_UNIT_TEST_TARGETS)
add_custom_target(unit_tests)
add_dependencies(unit_tests ${unit_test_targets})

# Every clearway command the README shows runs (with small sizes).
add_test(NAME clearway_readme_commands_run
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/readme_commands -P ${CMAKE_CURRENT_SOURCE_DIR}/game/readme_commands_test.cmake)
set_tests_properties(clearway_readme_commands_run PROPERTIES LABELS game TIMEOUT 900)

# Clearway as an installed package: examples/consumer built against a `cmake --install` into a scratch
# prefix, with a system and a vehicle of its own.
add_test(NAME clearway_package_consumer_example
  COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/consumer_example "-DGENERATOR=${CMAKE_GENERATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/consumer_test.cmake)
set_tests_properties(clearway_package_consumer_example PROPERTIES LABELS game TIMEOUT 600)
# Clearway as a subproject: add_subdirectory gives the libraries only, with no options leaking.
add_test(NAME clearway_as_a_subproject
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/subproject
          "-DGENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/subproject_test.cmake)
set_tests_properties(clearway_as_a_subproject PROPERTIES LABELS game TIMEOUT 300)

# SUMO traffic against real SUMO servers on loopback ports chosen at run time (tests/sumo). Built when
# the SUMO back end is (CW_HAVE_SUMO: Debian's sumo package, which make test installs).
if(CW_HAVE_SUMO)
  cw_test(cw_test_sumo sumo sumo/sumo_test.cpp sumo/in_process_test.cpp)
  target_link_libraries(cw_test_sumo PRIVATE cw_sumo cw_road)
  target_compile_definitions(cw_test_sumo PRIVATE CW_SUMO_ASSETS="${PROJECT_SOURCE_DIR}/assets/sumo")
endif()
if(CW_HAVE_SUMO)
  cw_test(cw_test_sumo_scene sumo game/sumo_scene_test.cpp)
  target_link_libraries(cw_test_sumo_scene PRIVATE cw_game PkgConfig::EPOXY)
  # The README's two drivers on one SUMO server, in windows on one virtual display.
  find_program(CW_XVFB_RUN xvfb-run)
  if(CW_XVFB_RUN)
    add_test(NAME clearway_sumo_two_drivers
             COMMAND ${CW_XVFB_RUN} -a ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clearway> -DREADME=${PROJECT_SOURCE_DIR}/README.md
                     -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sumo_two_drivers
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/game/sumo_two_drivers_test.cmake)
    set_tests_properties(clearway_sumo_two_drivers PROPERTIES LABELS sumo TIMEOUT 400)
  endif()
endif()
