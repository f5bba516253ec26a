cmake_minimum_required(VERSION 3.16)
project(spot_control VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

# The controller side of the robot: no Bullet, no simulator. It sees the robot only through
# robot_interface.h (JointCommand out, SensorData in); test/no_bullet.cmake checks the link.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spot_kinematics 0.1 REQUIRED)

spot_add_library(spot_control
  src/joint_trajectory.cc
  src/gait_trajectory.cc
  src/posture_feedback.cc
  src/feedforward.cc
  src/state_estimator.cc
  src/qp_solver.cc
  src/centroidal_mpc.cc
  src/tracker.cc)
target_link_libraries(spot_control PUBLIC Eigen3::Eigen spot_kinematics::spot_kinematics)

# The MPC's solve-time bench (docs/benchmarks_spot_sim.md); spot_io for its clock and quantiles
# (the bench only: the library does not use it).
find_package(spot_io 0.1 REQUIRED)
add_executable(spot_control_mpc_bench bench/mpc_bench.cc)
target_link_libraries(spot_control_mpc_bench PRIVATE spot_control spot_io::spot_io)
install(TARGETS spot_control_mpc_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_control)
spot_install_package(TARGETS spot_control
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "spot_kinematics 0.1")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_control_test
    SOURCES test/trajectory_test.cc test/posture_test.cc test/sensor_data_test.cc
            test/estimator_test.cc test/tracker_test.cc test/swing_clearance_test.cc
            test/mpc_test.cc
    LIBS spot_control)
  # spot_control and its test program load no Bullet library (ldd: the whole dependency tree),
  # and no spot_control source or header includes a Bullet header.
  add_test(NAME spot_control_links_no_bullet
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:spot_control> -DEXE=$<TARGET_FILE:spot_control_test>
            -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/test/no_bullet.cmake)
endif()
