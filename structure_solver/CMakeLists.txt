# rotor::structure: pure numerics (Eigen, Spectra, CHOLMOD). Never DDS or protobuf (DESIGN.md section 2).
add_library(rotor_structure
  src/section_properties.cpp
  src/blade_definition.cpp
  src/element.cpp
  src/beam_model.cpp
  src/equilibrium.cpp
  src/eigen_solvers.cpp
  src/modal.cpp
  src/damping.cpp
  src/newmark.cpp
  src/loads.cpp
  src/blade_dynamics.cpp)
add_library(rotor::structure ALIAS rotor_structure)
target_include_directories(rotor_structure PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(rotor_structure PUBLIC cxx_std_20)
target_link_libraries(rotor_structure PUBLIC Eigen3::Eigen PRIVATE Spectra::Spectra SuiteSparse::CHOLMOD)

# Drivers (case file, coupler participant) build on the library; they are optional for library users.
add_subdirectory(driver)
