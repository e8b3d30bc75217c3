# rotor::flow - pure-numerics full-potential flow solver (no DDS, no protobuf).
add_library(rotor_flow
  src/grid.cpp
  src/grid_motion.cpp
  src/potential_solver.cpp
  src/loads.cpp
  src/steady_newton.cpp
  src/anderson.cpp
  src/switch_kernel.cpp
  src/turn_kernel.cpp
  src/row_kernels.cpp)
add_library(rotor::flow ALIAS rotor_flow)
target_include_directories(rotor_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rotor_flow PUBLIC cxx_std_20)
target_link_libraries(rotor_flow PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
# The switch kernel only: fast-math makes glibc declare its vector exp/log1p (libmvec), so the row loop
# vectorises. Its inputs are finite by construction (M^2 is floored) and it has no reductions.
set_source_files_properties(src/switch_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
# The rotation sines of the grid motion, for glibc's vector sin; angles are finite (validated motion).
set_source_files_properties(src/turn_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
# The row kernels (density, fluxes, face metrics): sqrt without errno (its argument is floored
# positive), so the density loop vectorises.
set_source_files_properties(src/row_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
