# rotor-flow driver pieces without a flow solve: the whole-blade load blend and interpolation
# (blade_loads.hpp), the azimuth record and inflow harmonics (flow_inflow.hpp), what the case
# gives the PRESCRIBED_WAKE inflow (flow_case.hpp), and the elastic rates of the blade elements
# (flow_run.hpp), the trim's flapping blade from the case (aero_case.hpp), and RotorRun's coupled
# marching on a coarse grid (test_coupled_march.cpp).
rotor_add_gtest(NAME flow_driver_unit_tests LABEL unit
  SOURCES test_blade_loads.cpp test_flow_inflow.cpp test_prescribed_wake_case.cpp test_elastic_rate.cpp
    test_coupled_march.cpp test_profile_drag.cpp test_trim_case.cpp
  LIBS rotor_flow_node TIMEOUT 60)
