# One folder per system, each over component arrays and depending only on engine/ (DESIGN.md §2). Headers
# are included as <clearway/physics/car.hpp> and so on; each system is the target clearway::<name>, and
# clearway::systems links them all.
foreach(system spatial render road visibility physics traffic)
  add_subdirectory(clearway/${system})
endforeach()
add_library(cw_systems INTERFACE)
target_link_libraries(cw_systems INTERFACE cw_spatial cw_render cw_road cw_visibility cw_physics cw_traffic)
clearway_library(cw_systems systems)
if(CW_HAVE_SUMO)
  add_subdirectory(clearway/sumo)
endif()
