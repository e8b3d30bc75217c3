# Tiers are ctest labels: unit, integration, validation. Each component owns a subfolder per tier.
foreach(tier unit integration validation)
  rotor_add_component_dirs(${CMAKE_CURRENT_SOURCE_DIR}/${tier})
endforeach()
if(ROTOR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
