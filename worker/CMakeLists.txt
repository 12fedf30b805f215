# Robot physics and the MRAC closed loop: plain libraries (Eigen, Abseil), no gRPC.
add_library(pumatune_robot
  robot/model.cc
  robot/puma560.cc
  robot/kinematics.cc
  robot/dynamics.cc)
target_include_directories(pumatune_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_robot PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings)
