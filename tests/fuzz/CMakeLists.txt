# Fuzz targets (libFuzzer's LLVMFuzzerTestOneInput) for every loader of user files: OpenDRIVE, glTF,
# recordings, settings.json and input.json, vehicle definitions, scene files.
#   - Every build: cw_fuzz_replay_<target> feeds the seed corpus and the regression corpus (inputs that
#     once crashed or hung, tests/fuzz/regressions/<target>/) through the target once, as tests.
#   - CW_FUZZ=ON (clang, `make fuzz`): cw_fuzz_<target>, instrumented libFuzzer binaries that
#     scripts/fuzz.sh runs for a given time each.
set(fuzz_seeds_xodr ${PROJECT_SOURCE_DIR}/assets/roads ${PROJECT_SOURCE_DIR}/../shared/data/xodr)
set(fuzz_seeds_gltf ${PROJECT_SOURCE_DIR}/../shared/data/gltf ${CMAKE_BINARY_DIR}/assets/vehicles)
set(fuzz_seeds_recording ${PROJECT_SOURCE_DIR}/../shared/data/recordings)
set(fuzz_seeds_json_config ${CMAKE_CURRENT_SOURCE_DIR}/corpus/json_config)
set(fuzz_seeds_vehicle ${PROJECT_SOURCE_DIR}/assets/vehicles)
set(fuzz_seeds_scene ${PROJECT_SOURCE_DIR}/assets/scenes)
set(fuzz_libs_xodr cw_road)
set(fuzz_libs_gltf cw_assets)
set(fuzz_libs_recording cw_input)
set(fuzz_libs_json_config cw_hud cw_input)
set(fuzz_libs_vehicle cw_content)
set(fuzz_libs_scene cw_game)

set(fuzz_targets xodr gltf recording json_config vehicle scene)
add_custom_target(fuzzers)
if(CW_FUZZ)
  add_dependencies(fuzzers default_assets)  # the generated .glb files seed the glTF target
endif()
foreach(t IN LISTS fuzz_targets)
  set(seeds "")
  foreach(d IN LISTS fuzz_seeds_${t})
    if(EXISTS ${d} OR d MATCHES "^${CMAKE_BINARY_DIR}")
      list(APPEND seeds ${d})
    endif()
  endforeach()
  if(CW_FUZZ)
    add_executable(cw_fuzz_${t} ${t}_fuzz.cpp)
    target_link_libraries(cw_fuzz_${t} PRIVATE ${fuzz_libs_${t}} cw_options)
    target_include_directories(cw_fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_options(cw_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers cw_fuzz_${t})
    # One line per target for scripts/fuzz.sh: name, binary, seed folders.
    string(REPLACE ";" " " seed_words "${seeds}")
    file(APPEND ${CMAKE_BINARY_DIR}/fuzz_targets.txt.in "${t} $<TARGET_FILE:cw_fuzz_${t}> ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t} ${seed_words}\n")
  else()
    add_executable(cw_fuzz_replay_${t} ${t}_fuzz.cpp replay_main.cpp)
    target_link_libraries(cw_fuzz_replay_${t} PRIVATE ${fuzz_libs_${t}} cw_options)
    target_include_directories(cw_fuzz_replay_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(t STREQUAL "gltf")
      add_dependencies(cw_fuzz_replay_${t} default_assets)  # the generated .glb files seed it
    endif()
    set_property(GLOBAL APPEND PROPERTY CW_UNIT_TEST_TARGETS cw_fuzz_replay_${t})
    add_test(NAME fuzz_corpus_replays_${t}
             COMMAND cw_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t} ${seeds})
    set_tests_properties(fuzz_corpus_replays_${t} PROPERTIES LABELS unit TIMEOUT 120
                         PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* inputs")
  endif()
endforeach()
if(CW_FUZZ)
  file(READ ${CMAKE_BINARY_DIR}/fuzz_targets.txt.in lines)
  file(REMOVE ${CMAKE_BINARY_DIR}/fuzz_targets.txt.in)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz_targets.txt CONTENT "${lines}")
endif()
